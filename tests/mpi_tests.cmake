# Multi-rank tests: real ranks through mpiexec (tests/mpi/mpi_tests.sh). With MPI off they
# are not registered: the build then has no multi-rank mode to test.
if(SPH_HAVE_MPI)
  find_program(SPH_MPIEXEC NAMES mpiexec REQUIRED)
  find_program(SPH_H5DIFF NAMES h5diff REQUIRED)
  # The equivalence cases also compare against a build without MPI, configured and built
  # here once (a fixture), as a user would with -DSPH_WITH_MPI=OFF.
  set(SPH_NOMPI_DIR ${CMAKE_CURRENT_BINARY_DIR}/nompi_build)
  add_test(NAME mpi.build_without_mpi
    COMMAND bash -c "cmake -S ${PROJECT_SOURCE_DIR} -B ${SPH_NOMPI_DIR} -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPH_WITH_MPI=OFF -DSPH_BUILD_TESTS=ON -DSPH_BUILD_BENCH=OFF > ${SPH_NOMPI_DIR}.log 2>&1 && cmake --build ${SPH_NOMPI_DIR} >> ${SPH_NOMPI_DIR}.log 2>&1 && ! ldd ${SPH_NOMPI_DIR}/lib/libsph.so | grep -q libmpi")
  set_tests_properties(mpi.build_without_mpi PROPERTIES FIXTURES_SETUP nompi TIMEOUT 900 LABELS mpi)
  # The build without MPI passes its own suite (the same tests, less the multi-rank ones).
  add_test(NAME mpi.without_mpi_suite
    COMMAND ctest --test-dir ${SPH_NOMPI_DIR} --output-on-failure)
  set_tests_properties(mpi.without_mpi_suite PROPERTIES FIXTURES_REQUIRED nompi TIMEOUT 1200 LABELS mpi)
  foreach(case equivalence_2d equivalence_3d equivalence_bounded equivalence_rk4_emitter
               equivalence_adaptive_leapfrog equivalence_wcsph equivalence_wcsph_dynamic_rk4 halo migration balance restart failure
               parallel_snapshot)
    set(extra "")
    if(case MATCHES "^equivalence")
      set(extra ${SPH_NOMPI_DIR}/drivers/sph)
    endif()
    add_test(NAME mpi.${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_tests.sh ${case} $<TARGET_FILE:sph_driver>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work/${case} ${extra})
    set_tests_properties(mpi.${case} PROPERTIES TIMEOUT 900 LABELS mpi)
    if(case MATCHES "^equivalence")
      set_tests_properties(mpi.${case} PROPERTIES FIXTURES_REQUIRED nompi)
    endif()
  endforeach()
endif()
