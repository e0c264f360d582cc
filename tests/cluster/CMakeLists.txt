# The README's Slurm array job on a one-node cluster started by the test (label "cluster";
# CI runs it, as root). It uses both cores, so it runs alone.
add_test(NAME slurm_array
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:vigo> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_array)
set_tests_properties(slurm_array PROPERTIES LABELS "cluster" RUN_SERIAL TRUE TIMEOUT 900)
