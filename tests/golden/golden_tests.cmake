# Golden state hashes (tests/golden/golden.py): every shipped scene for a fixed number of
# steps must reproduce tests/golden/hashes.txt serially, with 2 threads and under 3 ranks.
# Regenerate only for a change meant to alter results (see golden.py's header).
find_program(SPH_GOLDEN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_GOLDEN_PYTHON3)
  find_program(SPH_GOLDEN_PYTHON3 python3)
endif()
set(SPH_GOLDEN ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py)
add_test(NAME golden.serial
  COMMAND ${SPH_GOLDEN_PYTHON3} ${SPH_GOLDEN} check --sph $<TARGET_FILE:sph_driver> --threads 1)
add_test(NAME golden.threads2
  COMMAND ${SPH_GOLDEN_PYTHON3} ${SPH_GOLDEN} check --sph $<TARGET_FILE:sph_driver> --threads 2)
set_tests_properties(golden.serial golden.threads2 PROPERTIES TIMEOUT 600 LABELS golden)
if(SPH_HAVE_MPI)
  add_test(NAME golden.ranks3
    COMMAND ${SPH_GOLDEN_PYTHON3} ${SPH_GOLDEN} check --sph $<TARGET_FILE:sph_driver> --ranks 3)
  set_tests_properties(golden.ranks3 PROPERTIES TIMEOUT 900 LABELS "golden;mpi")
endif()
