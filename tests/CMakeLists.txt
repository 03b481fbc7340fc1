find_package(GTest REQUIRED)
include(GoogleTest)
# Every tests/test_*.cpp is one suite executable; ctest discovers its cases.
file(GLOB SPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SPH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} test_util.cpp)
  target_link_libraries(${name} PRIVATE sph_static GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPH_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SPH_EXE="$<TARGET_FILE:sph_driver>")
  add_dependencies(${name} sph_driver)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 900)
endforeach()
# Non-gtest tests (ParaView scripts, install check) register themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/extra_tests.cmake OPTIONAL)
add_test(NAME install.downstream_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/downstream ${CMAKE_CURRENT_BINARY_DIR}/downstream_work)
set_tests_properties(install.downstream_find_package PROPERTIES TIMEOUT 300)
include(${CMAKE_CURRENT_SOURCE_DIR}/mpi_tests.cmake)
# The library and its suites under ASan and UBSan (a second tree).
include(${CMAKE_CURRENT_SOURCE_DIR}/sanitize/sanitize_tests.cmake)
# Golden state hashes of every shipped scene, serial, 2 threads and 3 ranks.
include(${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_tests.cmake)
# Batch jobs: stopping, resuming, checkpoints, the output directory (real processes).
include(${CMAKE_CURRENT_SOURCE_DIR}/lifecycle/lifecycle_tests.cmake)
# The public API under several ranks.
include(${CMAKE_CURRENT_SOURCE_DIR}/api/api_tests.cmake)
# The layout rules of lib/src: includes point down, no cycle, schemes and integrators
# self-contained (tests/layout/check_layout.py, docs/DESIGN.md).
find_program(SPH_LAYOUT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME layout.dependency_rules COMMAND ${SPH_LAYOUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py)
# Quick runs of the periodic validation cases (Taylor-Green, Poiseuille) against loose bounds.
include(${CMAKE_CURRENT_SOURCE_DIR}/validation_tests.cmake)
# The benchmark harnesses' own tests (bench/accuracy_vs_speed, bench/peer_pysph).
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_tests.cmake)
# The scaling model's check: halo counters of a tiny run against the lattice, the model's
# internal consistency (bench/scaling_model.py).
include(${CMAKE_CURRENT_SOURCE_DIR}/scaling_model_tests.cmake)
# Every test without hwloc's GL component: under MPI (MPI_Init, mpiexec) it connects to every
# X display it finds (:0, :1, ...), and a display that another test's Xvfb takes down
# mid-connection ends the process with Xlib's fatal I/O error. The tests look for no GPU.
get_property(sph_all_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${sph_all_tests} APPEND PROPERTY ENVIRONMENT "HWLOC_COMPONENTS=-gl")
