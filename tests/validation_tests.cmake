# The quick runs of the validation scripts (bench/validation, --quick --check): the
# Taylor-Green vortex and Poiseuille flow at coarse resolutions against the loose physical
# bounds the scripts' --check names (Taylor-Green: the early decay rate and the decay rate
# over the run within 10 % of the exact one, the error falling with the
# spacing; Poiseuille: the centre velocity within 5 % of the series, growing monotonically,
# a parabolic profile). The targets of the full runs (docs/RESULTS.md) are not asserted here.
find_program(SPH_VALIDATION_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_VALIDATION_PYTHON3)
  find_program(SPH_VALIDATION_PYTHON3 python3)
endif()
foreach(case taylor_green poiseuille)
  add_test(NAME validation.${case}_quick
    COMMAND ${SPH_VALIDATION_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/validation/${case}.py
            --quick --check --sph $<TARGET_FILE:sph_driver>
            --out ${CMAKE_CURRENT_BINARY_DIR}/validation_work/${case})
  set_tests_properties(validation.${case}_quick PROPERTIES TIMEOUT 300 LABELS validation)
endforeach()
