# vigo_runner: the episode loop and its facts recorder, the method registry, the batch of
# worker processes, sweeps, tracking evaluation and problem recording.
file(GLOB VIGO_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_runner ${VIGO_RUNNER_SOURCES})
target_link_libraries(vigo_runner PUBLIC vigo_results vigo_planning vigo_perception vigo_sensors vigo_sim
                      PRIVATE vigo_warnings)
target_compile_definitions(vigo_runner PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
