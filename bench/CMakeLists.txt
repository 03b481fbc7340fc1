file(GLOB SPH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src ${SPH_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_compile_options(bench_${name} PRIVATE ${SPH_C_FLAGS})
  target_link_libraries(bench_${name} PRIVATE sph_static)
endforeach()

# The roofline's kernels (clock, FMA peak, triad) in their own translation unit, built for
# the machine at hand so the compiler vectorises them with its widest units.
include(CheckCCompilerFlag)
check_c_compiler_flag(-march=native SPH_BENCH_HAVE_MARCH_NATIVE)
check_c_compiler_flag(-mprefer-vector-width=512 SPH_BENCH_HAVE_VECTOR_WIDTH)
add_library(bench_hw_peak OBJECT roofline/hw_peak.c)
# ISO C mode (-std=c11) turns contraction off by default: a*m + c must become an FMA here.
target_compile_options(bench_hw_peak PRIVATE -O3 -Wall -Wextra -ffp-contract=fast)
if(SPH_BENCH_HAVE_MARCH_NATIVE)
  target_compile_options(bench_hw_peak PRIVATE -march=native)
endif()
if(SPH_BENCH_HAVE_VECTOR_WIDTH)
  target_compile_options(bench_hw_peak PRIVATE -mprefer-vector-width=512)
endif()
# The same multiply-add kernel with the library's own flags: the peak as the library is built.
add_library(bench_hw_peak_base OBJECT roofline/hw_peak_base.c)
target_compile_options(bench_hw_peak_base PRIVATE -O3 ${SPH_C_FLAGS})
target_sources(bench_throughput PRIVATE $<TARGET_OBJECTS:bench_hw_peak>
                                        $<TARGET_OBJECTS:bench_hw_peak_base>)
target_include_directories(bench_throughput PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/roofline)
