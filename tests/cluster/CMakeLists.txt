# The recipes in cluster/ (docs/cluster.md), run as they are by tests/cluster/cluster_test.sh:
# the Slurm ones on a private single-node cluster that each test starts and stops (label slurm;
# one cluster at a time, as each one's node offers all the machine's CPUs), GNU parallel's under
# label cli.
foreach(case slurm_array_shards slurm_array_tiles slurm_failed_strip_cancels_merge)
  add_test(NAME cluster.${case} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:phong> ${PROJECT_SOURCE_DIR} ${case})
  set_tests_properties(cluster.${case} PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 RESOURCE_LOCK phong_slurm_cluster TIMEOUT 300)
endforeach()
add_test(NAME cluster.parallel_shards COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.sh $<TARGET_FILE:phong> ${PROJECT_SOURCE_DIR} parallel_shards)
set_tests_properties(cluster.parallel_shards PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
