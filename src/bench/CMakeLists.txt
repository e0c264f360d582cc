# vigo_bench: every .cpp in this folder.
file(GLOB VIGO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(vigo_bench ${VIGO_BENCH_SOURCES})
target_link_libraries(vigo_bench PUBLIC vigo_planning SQLite::SQLite3 nlohmann_json::nlohmann_json PRIVATE vigo_warnings)
target_compile_definitions(vigo_bench PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(vigo_bench PRIVATE ${VIGO_GENERATED_DIR})
add_dependencies(vigo_bench vigo_code_version)
target_link_libraries(vigo_bench PUBLIC opencv_imgproc opencv_videoio)
