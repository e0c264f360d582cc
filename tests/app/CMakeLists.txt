# Every test_*.cpp here is one GoogleTest program linked against vigo_results (the
# end-to-end tests run the `vigo` program and read what it writes).
file(GLOB VIGO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${VIGO_TESTS})
  get_filename_component(name ${src} NAME_WE)
  vigo_add_test(${name} SOURCES ${src} LIBS vigo_results)
endforeach()
# The translated Gazebo worlds are read as environments.
target_link_libraries(test_gazebo_translation PRIVATE vigo_sim)
# The end-to-end tests run the `vigo` program itself.
add_dependencies(test_cli vigo)
add_dependencies(test_bench_cli vigo)
add_dependencies(test_failures_cli vigo)
add_dependencies(test_workers_cli vigo)
# The plotting scripts are tested on a database that `vigo bench` makes.
add_dependencies(test_plot_scripts vigo)

# CI regression of success rates: the reduced benchmark (run 0 of the paper suite, 84
# episodes) against the committed baseline. It uses both cores, so it runs alone.
add_test(NAME ci_regression
         COMMAND sh -c "rm -f ci_regression.sqlite ci_regression.sqlite-journal && \
$<TARGET_FILE:vigo> bench ${PROJECT_SOURCE_DIR}/scenarios/ci.yaml --jobs 2 -q \
--db ci_regression.sqlite --check ${PROJECT_SOURCE_DIR}/results/ci_baseline.json"
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(ci_regression PROPERTIES LABELS "ci" RUN_SERIAL TRUE TIMEOUT 1800)
