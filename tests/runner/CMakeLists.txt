# Every test_*.cpp here is one GoogleTest program linked against vigo_runner.
file(GLOB VIGO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${VIGO_TESTS})
  get_filename_component(name ${src} NAME_WE)
  vigo_add_test(${name} SOURCES ${src} LIBS vigo_runner)
endforeach()
