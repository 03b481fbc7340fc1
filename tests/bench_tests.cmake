# Tests of the benchmark harnesses that run no sweep and need no PySPH: the variants of
# bench/accuracy_vs_speed are scenes `sph check` accepts with their keys set (and the
# wcsph-only ones are refused on the graphics scheme), its Pareto front against brute
# force; the Taylor-Green figures of bench/peer_pysph on analytic velocity fields.
find_program(SPH_BENCH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SPH_BENCH_PYTHON3)
  find_program(SPH_BENCH_PYTHON3 python3)
endif()
add_test(NAME bench.accuracy_vs_speed_harness
  COMMAND ${SPH_BENCH_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/accuracy_vs_speed/test_accuracy_vs_speed.py
          $<TARGET_FILE:sph_driver>)
add_test(NAME bench.peer_pysph_taylor_green_metrics
  COMMAND ${SPH_BENCH_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/peer_pysph/test_peer_taylor_green.py)
set_tests_properties(bench.accuracy_vs_speed_harness bench.peer_pysph_taylor_green_metrics
  PROPERTIES TIMEOUT 120 LABELS bench)
# The surge-front measures of bench/validation/dam_break_front.py on particle blocks and
# wedges whose front is known.
add_test(NAME bench.dam_break_front_measures
  COMMAND ${SPH_BENCH_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/validation/test_dam_break_front.py)
set_tests_properties(bench.dam_break_front_measures PROPERTIES TIMEOUT 120 LABELS bench)
