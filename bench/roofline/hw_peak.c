/* hw_peak: see hw_peak.h. */
#define _POSIX_C_SOURCE 200809L
#include "hw_peak.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* 64 accumulators: 8 AVX-512 (16 AVX2) registers of independent chains, enough to cover
 * a 4-cycle FMA latency on two FMA ports. */
#define HW_FMA_ACC 64
#define HW_FMA_ITERS 100000L /* 6.4e6 multiply-adds: a few ms, shorter than a time slice */

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double hw_clock_ghz_measured(int reps)
{
#if defined(__x86_64__) && defined(__GNUC__)
    double best = 0.0;
    const long n = 500000L; /* loop trips, 16 dependent adds each: a few ms */
    for (int r = 0; r < reps; r++) {
        unsigned long x = (unsigned long)r, one = 1;
        const double t0 = wall_s();
        for (long i = 0; i < n; i++) {
            /* 16 adds, each waiting for the previous one: 16 cycles a trip; the loop's own
             * counter and branch run in parallel on other ports. */
            __asm__ volatile("add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
                             "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
                             "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
                             "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0"
                             : "+r"(x)
                             : "r"(one));
        }
        const double dt = wall_s() - t0;
        if (x == 0)
            fputc(' ', stderr); /* never: keeps x live */
        const double ghz = 16.0 * (double)n / dt * 1e-9;
        if (ghz > best)
            best = ghz;
    }
    return best;
#else
    (void)reps;
    return 0.0;
#endif
}

double hw_clock_ghz_cpuinfo(void)
{
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f)
        return 0.0;
    char line[512];
    double mhz = 0.0;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "cpu MHz", 7) == 0) {
            const char *p = strchr(line, ':');
            if (p)
                mhz = atof(p + 1);
            break;
        }
    fclose(f);
    return mhz * 1e-3;
}

#define HW_FMA_NAME hw_fma_peak_gflops
#include "fma_kernel.inc"

double hw_triad_gbs(long n, int reps, double *sink)
{
    double *a = malloc(sizeof *a * (size_t)n), *b = malloc(sizeof *b * (size_t)n),
           *c = malloc(sizeof *c * (size_t)n);
    if (!a || !b || !c) {
        free(a), free(b), free(c);
        return 0.0;
    }
    for (long i = 0; i < n; i++) { /* first touch: the pages exist before timing */
        a[i] = 0.0;
        b[i] = 1.0 + 1e-9 * (double)i;
        c[i] = 2.0;
    }
    volatile double vs = 3.0;
    const double s = vs;
    double best = 0.0;
    for (int r = 0; r < reps; r++) {
        const double t0 = wall_s();
        for (long i = 0; i < n; i++)
            a[i] = b[i] + s * c[i];
        const double dt = wall_s() - t0;
        const double g = 24.0 * (double)n / dt * 1e-9;
        if (g > best)
            best = g;
        b[r % n] = a[(r * 7) % n]; /* each repeat depends on the last */
    }
    *sink = a[n / 2] + a[n - 1];
    free(a), free(b), free(c);
    return best;
}
