/* hw_peak_base: the multiply-add kernel of hw_peak.h built with the library's own
 * instruction set (no -march): the peak the library's pair loops can reach as built. */
#define _POSIX_C_SOURCE 200809L
#include "hw_peak.h"

#include <time.h>

#define HW_FMA_ACC 64
#define HW_FMA_ITERS 100000L

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define HW_FMA_NAME hw_fma_peak_gflops_baseline
#include "fma_kernel.inc"
