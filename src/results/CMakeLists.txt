# vigo_results: the episode record, the SQLite store, the tables and the failure breakdown.
# Only vigo_core, SQLite and nlohmann-json: a results tool never links MuJoCo, OSMesa or OpenCV.
file(GLOB VIGO_RESULTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_results ${VIGO_RESULTS_SOURCES})
target_link_libraries(vigo_results PUBLIC vigo_core nlohmann_json::nlohmann_json
                      PRIVATE SQLite::SQLite3 vigo_warnings)
target_include_directories(vigo_results PRIVATE ${VIGO_GENERATED_DIR})
add_dependencies(vigo_results vigo_code_version)
