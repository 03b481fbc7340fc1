# Multi-rank tests: real ranks through mpiexec (tests/mpi/mpi_tests.sh). With MPI off they
# are not registered: the build then has no multi-rank mode to test.
if(SPH_HAVE_MPI)
  find_program(SPH_MPIEXEC NAMES mpiexec REQUIRED)
  find_program(SPH_H5DIFF NAMES h5diff REQUIRED)
  # The equivalence cases also compare against a build without MPI, configured and built
  # here once (a fixture), as a user would with -DSPH_WITH_MPI=OFF.
  set(SPH_NOMPI_DIR ${CMAKE_CURRENT_BINARY_DIR}/nompi_build)
  add_test(NAME mpi.build_without_mpi
    COMMAND bash -c "cmake -S ${PROJECT_SOURCE_DIR} -B ${SPH_NOMPI_DIR} -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPH_WITH_MPI=OFF -DSPH_BUILD_TESTS=ON -DSPH_BUILD_BENCH=OFF -DSPH_SANITIZE_TESTS=OFF > ${SPH_NOMPI_DIR}.log 2>&1 && cmake --build ${SPH_NOMPI_DIR} >> ${SPH_NOMPI_DIR}.log 2>&1 && libs=$(ldd ${SPH_NOMPI_DIR}/lib/libsph.so) && ! grep -q libmpi <<< \"$libs\"")
  # (ldd's output is captured before grep: `ldd | grep -q` can fail with SIGPIPE.)
  set_tests_properties(mpi.build_without_mpi PROPERTIES FIXTURES_SETUP nompi TIMEOUT 900 LABELS mpi)
  # The build without MPI passes its own suite (the same tests, less the multi-rank ones).
  add_test(NAME mpi.without_mpi_suite
    COMMAND ctest --test-dir ${SPH_NOMPI_DIR} --output-on-failure)
  set_tests_properties(mpi.without_mpi_suite PROPERTIES FIXTURES_REQUIRED nompi TIMEOUT 1200 LABELS mpi)
  foreach(case equivalence_2d equivalence_3d equivalence_bounded equivalence_rk4_emitter equivalence_open
               equivalence_adaptive_leapfrog equivalence_wcsph equivalence_wcsph_dynamic_rk4
               equivalence_shapes_2d equivalence_stl_3d equivalence_periodic equivalence_files equivalence_shifting probes halo migration
               balance restart failure memory parallel_snapshot verify disk_full layout
               equivalence_motion
               equivalence_bounded_total # energy bound: integrator.energy_bound total
               equivalence_clamp) # the tension limit: fluid.clamp_region band
    set(extra "")
    if(case MATCHES "^equivalence")
      set(extra ${SPH_NOMPI_DIR}/drivers/sph)
    endif()
    add_test(NAME mpi.${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_tests.sh ${case} $<TARGET_FILE:sph_driver>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work/${case} ${extra})
    set_tests_properties(mpi.${case} PROPERTIES TIMEOUT 900 LABELS mpi SKIP_RETURN_CODE 77)
    if(case MATCHES "^equivalence")
      set_tests_properties(mpi.${case} PROPERTIES FIXTURES_REQUIRED nompi)
    endif()
  endforeach()
  # A build against MPICH and MPICH's HDF5 (Debian: libmpich-dev, libhdf5-mpich-dev), chosen
  # explicitly next to the default MPI: configured and built once (a fixture), then the 2D
  # equivalence case under MPICH's mpiexec (hydra) on 2 ranks against the same build's plain
  # run and the build without MPI.
  set(SPH_MPICH_MPICC /usr/bin/mpicc.mpich CACHE FILEPATH "MPICH's mpicc for the mpi.mpich_* tests")
  set(SPH_MPICH_MPIEXEC /usr/bin/mpiexec.mpich CACHE FILEPATH "MPICH's mpiexec for the mpi.mpich_* tests")
  set(SPH_MPICH_HDF5_ROOT /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/hdf5/mpich CACHE PATH
    "MPICH's HDF5 for the mpi.mpich_* tests")
  set(SPH_MPICH_DIR ${CMAKE_CURRENT_BINARY_DIR}/mpich_build)
  add_test(NAME mpi.build_mpich
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpich_build.sh ${PROJECT_SOURCE_DIR} ${SPH_MPICH_DIR}
            ${SPH_MPICH_MPICC} ${SPH_MPICH_HDF5_ROOT})
  set_tests_properties(mpi.build_mpich PROPERTIES FIXTURES_SETUP mpich TIMEOUT 900 LABELS mpi)
  add_test(NAME mpi.mpich_equivalence_2d
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_tests.sh equivalence_2d ${SPH_MPICH_DIR}/drivers/sph
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_work/mpich_equivalence_2d
            ${SPH_NOMPI_DIR}/drivers/sph)
  set_tests_properties(mpi.mpich_equivalence_2d PROPERTIES TIMEOUT 900 LABELS mpi
    FIXTURES_REQUIRED "mpich;nompi"
    ENVIRONMENT "SPH_MPIEXEC=${SPH_MPICH_MPIEXEC};SPH_MPI_RANKS=2")
endif()
