# The library and its GoogleTest suites under ASan and UBSan (gcc): a second tree without
# MPI, configured and built once (a fixture), then every test_* suite of that tree
# (tests/sanitize/run_suites.sh). Not registered in that tree itself, nor in the other
# trees the tests build (SPH_SANITIZE_TESTS=OFF there).
option(SPH_SANITIZE_TESTS "Register the sanitize.* tests (an ASan+UBSan tree)" ON)
if(SPH_SANITIZE_TESTS)
  set(SPH_SANITIZE_DIR ${CMAKE_CURRENT_BINARY_DIR}/sanitize_build)
  set(SPH_SANITIZE_FLAGS "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
  add_test(NAME sanitize.build
    COMMAND bash -c "cmake -S ${PROJECT_SOURCE_DIR} -B ${SPH_SANITIZE_DIR} -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ -DSPH_WITH_MPI=OFF -DSPH_BUILD_BENCH=OFF -DSPH_BUILD_TESTS=ON -DSPH_SANITIZE_TESTS=OFF '-DCMAKE_C_FLAGS=${SPH_SANITIZE_FLAGS}' '-DCMAKE_CXX_FLAGS=${SPH_SANITIZE_FLAGS}' > ${SPH_SANITIZE_DIR}.log 2>&1 && cmake --build ${SPH_SANITIZE_DIR} -j2 >> ${SPH_SANITIZE_DIR}.log 2>&1 || { tail -n 40 ${SPH_SANITIZE_DIR}.log; exit 1; }")
  set_tests_properties(sanitize.build PROPERTIES FIXTURES_SETUP sanitize TIMEOUT 1200 LABELS sanitize)
  add_test(NAME sanitize.unit_tests
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/run_suites.sh ${SPH_SANITIZE_DIR})
  set_tests_properties(sanitize.unit_tests PROPERTIES FIXTURES_REQUIRED sanitize TIMEOUT 1800
    LABELS sanitize)
endif()
