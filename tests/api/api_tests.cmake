# The public API under real ranks: the count and the ids sph_sim_field hands back under 3
# ranks (tests/api/field_count.c). The program calls MPI itself to add up the ranks' counts,
# so it exists only in the MPI build.
if(SPH_HAVE_MPI)
  add_executable(test_api_field_count ${CMAKE_CURRENT_SOURCE_DIR}/api/field_count.c)
  target_link_libraries(test_api_field_count PRIVATE sph MPI::MPI_C)
  add_test(NAME mpi.api_field_count
    COMMAND ${SPH_MPIEXEC} --allow-run-as-root --oversubscribe --bind-to none -n 3
            $<TARGET_FILE:test_api_field_count> ${PROJECT_SOURCE_DIR}/drivers/scenes/dam_break_2d.yaml 20)
  set_tests_properties(mpi.api_field_count PROPERTIES TIMEOUT 300 LABELS mpi)
endif()
