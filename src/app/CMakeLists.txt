# The `vigo` command.
file(GLOB VIGO_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(vigo ${VIGO_APP_SOURCES})
target_link_libraries(vigo PRIVATE vigo_viz vigo_runner vigo_results CLI11::CLI11 opencv_core opencv_imgcodecs vigo_warnings)
target_compile_definitions(vigo PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The report script and its template, beside the binary (vigo report runs report/report.py).
foreach(f report.py report.html.j2)
  configure_file(${PROJECT_SOURCE_DIR}/tools/report/${f} ${CMAKE_CURRENT_BINARY_DIR}/report/${f} COPYONLY)
endforeach()
