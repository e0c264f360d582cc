include(GoogleTest)

# Under the sanitizers, ignore what the Mesa driver keeps for the life of the process.
set(VIGO_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# vigo_add_test(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [LABELS l1 l2])
# One GoogleTest executable per call; its tests are registered with ctest individually.
# Label "long" marks runs that CI executes only in their reduced form.
function(vigo_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main vigo_warnings)
  target_compile_definitions(${name} PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VIGO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "${VIGO_TEST_ENV}"
                       DISCOVERY_TIMEOUT 120)
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(sensors)
add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(results)
add_subdirectory(runner)
add_subdirectory(viz)
add_subdirectory(app)
add_subdirectory(report)
add_subdirectory(cluster)
add_subdirectory(fuzz)

# Formatting is checked like everything else: every .h and .cpp under src/ and tests/ as the
# root .clang-format says (`clang-format -i FILE` fixes one). Label unit, so CI runs it.
file(GLOB_RECURSE VIGO_FORMATTED_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/src/*.h ${PROJECT_SOURCE_DIR}/src/*.cpp
     ${PROJECT_SOURCE_DIR}/tests/*.h ${PROJECT_SOURCE_DIR}/tests/*.cpp)
find_program(VIGO_CLANG_FORMAT clang-format)
if(VIGO_CLANG_FORMAT)
  add_test(NAME clang_format
           COMMAND ${VIGO_CLANG_FORMAT} --dry-run --Werror ${VIGO_FORMATTED_SOURCES}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  add_test(NAME clang_format
           COMMAND ${CMAKE_COMMAND} -E echo "clang-format not found: tools/bootstrap.sh installs it")
  set_tests_properties(clang_format PROPERTIES WILL_FAIL TRUE)
endif()
set_tests_properties(clang_format PROPERTIES LABELS unit)
