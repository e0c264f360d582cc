# vigo_sim: every .cpp in this folder.
file(GLOB VIGO_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_sim ${VIGO_SIM_SOURCES})
target_link_libraries(vigo_sim PUBLIC vigo_core mujoco::mujoco PkgConfig::OSMESA PRIVATE vigo_warnings)
