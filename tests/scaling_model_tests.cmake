# The scaling model (bench/scaling_model.py check): a tiny run's halo counters on 2 and 3
# ranks against the lattice's count (within 2 %), and the model's internal consistency with
# the committed measured costs (P = 1 is the compute term, strong efficiency never rises,
# the slab layer limit, the interior halo share 2 support / thickness, 3D blocks' halo at
# most the slabs', speed-up P with no decomposition cost). No timing is asserted. Without
# MPI only the model's part runs.
find_program(SPH_MODEL_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_MODEL_PYTHON3)
  find_program(SPH_MODEL_PYTHON3 python3)
endif()
if(SPH_HAVE_MPI)
  find_program(SPH_MODEL_MPIEXEC NAMES mpiexec REQUIRED)
  add_test(NAME bench.scaling_model_check
    COMMAND ${SPH_MODEL_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scaling_model.py check
            --sph $<TARGET_FILE:sph_driver>
            --mpiexec "${SPH_MODEL_MPIEXEC} --allow-run-as-root --oversubscribe --bind-to none"
            --work ${CMAKE_CURRENT_BINARY_DIR}/scaling_model_check)
else()
  add_test(NAME bench.scaling_model_check
    COMMAND ${SPH_MODEL_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scaling_model.py check)
endif()
set_tests_properties(bench.scaling_model_check PROPERTIES TIMEOUT 300 LABELS bench)
