/* fma_kernel.inc: the multiply-add kernel of hw_peak.h, included by each translation unit
 * that builds it for an instruction set: hw_peak.c (-march=native, the core's peak) and
 * hw_peak_base.c (the library's own flags: the peak its pair loops can reach). Defines
 * HW_FMA_NAME(int reps, double *sink); needs wall_s() and HW_FMA_ACC, HW_FMA_ITERS. */
double HW_FMA_NAME(int reps, double *sink)
{
    volatile double vm = 0.9999999, vc = 1e-7; /* unknown to the compiler */
    const double m = vm, c = vc;
    double best = 0.0, total = 0.0;
    for (int r = 0; r < reps; r++) {
        double a[HW_FMA_ACC];
        for (int k = 0; k < HW_FMA_ACC; k++)
            a[k] = 1.0 + 1e-3 * k + r;
        const double t0 = wall_s();
        for (long it = 0; it < HW_FMA_ITERS; it++)
            for (int k = 0; k < HW_FMA_ACC; k++)
                a[k] = a[k] * m + c;
        const double dt = wall_s() - t0;
        for (int k = 0; k < HW_FMA_ACC; k++)
            total += a[k];
        const double g = 2.0 * HW_FMA_ACC * (double)HW_FMA_ITERS / dt * 1e-9;
        if (g > best)
            best = g;
    }
    *sink = total;
    return best;
}

