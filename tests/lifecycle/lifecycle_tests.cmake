# Batch-job lifecycle (tests/lifecycle/lifecycle.py): real processes stopped by SIGTERM,
# SIGINT, SIGUSR1 or the stop file, a second signal, one rank of two signalled, the
# wall-time limit, checkpoints, the used-directory guard, --overwrite, --restart latest past
# a truncated snapshot, the affinity warning. No assertion depends on timing.
find_program(SPH_LIFECYCLE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(SPH_LIFECYCLE_CASES sigterm sigint sigusr1 stop_file second_signal max_wall_time
    checkpoints used_dir overwrite restart_corrupt affinity)
if(SPH_HAVE_MPI)
  list(APPEND SPH_LIFECYCLE_CASES mpi_one_rank)
endif()
foreach(case ${SPH_LIFECYCLE_CASES})
  add_test(NAME lifecycle.${case}
    COMMAND ${SPH_LIFECYCLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/lifecycle/lifecycle.py ${case}
            $<TARGET_FILE:sph_driver> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/lifecycle_work/${case})
  set_tests_properties(lifecycle.${case} PROPERTIES TIMEOUT 900 LABELS lifecycle)
endforeach()
