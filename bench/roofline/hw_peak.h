/* hw_peak: the core's own limits for the throughput benchmark's roofline: its clock, its
 * double-precision peak and its memory bandwidth, each measured by a small kernel.
 *
 * Invariants:
 * - This translation unit is compiled with -O3 -march=native (bench/CMakeLists.txt), apart
 *   from the library and the benchmark, so the compiler vectorises the FMA kernel with the
 *   widest units of the build machine; the figures are those of the machine that built it.
 * - Every kernel runs on the calling thread only (one core), and its result feeds a sink
 *   the caller can print, so the compiler cannot drop the work.
 * - Nothing here touches the library's state.
 * - Each repeat is short (a few ms for the clock and the FMA kernel) and the best repeat is
 *   kept: on a shared machine a repeat that ran undisturbed for its whole length is likely
 *   among many short ones, and other work only ever makes a repeat slower. */
#ifndef SPH_BENCH_HW_PEAK_H
#define SPH_BENCH_HW_PEAK_H

#ifdef __cplusplus
extern "C" {
#endif

/* GHz from a calibrated chain of dependent integer adds (one cycle each on every x86 core
 * since the Pentium Pro): cycles = adds, seconds by the wall clock. Best of `reps`. 0 when
 * the build has no x86-64 inline assembly. */
double hw_clock_ghz_measured(int reps);
/* "cpu MHz" of /proc/cpuinfo (the first core), in GHz; 0 when absent. */
double hw_clock_ghz_cpuinfo(void);
/* GFLOP/s of one thread in a multiply-add kernel over HW_FMA_ACC independent
 * accumulators (2 flops per multiply-add). Best of `reps`. *sink receives the sum. */
double hw_fma_peak_gflops(int reps, double *sink);
/* The same kernel built with the library's flags (hw_peak_base.c: no -march, so the
 * baseline instruction set of the target, SSE2 on x86-64): the peak of the library's
 * pair loops as built. */
double hw_fma_peak_gflops_baseline(int reps, double *sink);
/* GB/s of one thread in a STREAM triad a[i] = b[i] + s c[i] over n doubles per array
 * (24 bytes per element counted, as STREAM does; choose n so 24 n is well above the last
 * level cache). Best of `reps`; 0 when the arrays cannot be allocated. */
double hw_triad_gbs(long n, int reps, double *sink);

#ifdef __cplusplus
}
#endif
#endif
