# vigo_planning: every .cpp in this folder.
file(GLOB VIGO_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_planning ${VIGO_PLANNING_SOURCES})
target_link_libraries(vigo_planning PUBLIC vigo_perception PkgConfig::LBFGS PRIVATE vigo_warnings)
