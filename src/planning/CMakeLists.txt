# vigo_planning: every .cpp in this folder. Only vigo_core and liblbfgs: no simulator, camera,
# OpenCV or perception (planners see the map through core/map_view.h).
file(GLOB VIGO_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_planning ${VIGO_PLANNING_SOURCES})
target_link_libraries(vigo_planning PUBLIC vigo_core PRIVATE PkgConfig::LBFGS vigo_warnings)
