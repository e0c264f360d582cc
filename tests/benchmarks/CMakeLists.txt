# Benchmark programs (Google Benchmark): every bench_*.cpp here is one program linked
# against the whole library. They are built, never run by ctest.
file(GLOB VIGO_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${VIGO_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vigo_runner benchmark::benchmark vigo_warnings)
  target_compile_definitions(${name} PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
