/* exact_sum: see exact_sum.h. */
#include "base/exact_sum.h"

#include <math.h>
#include <stdlib.h>

#include "base/comm.h"

/* (__int128)v for |v| < 2^71, without the library's 128-bit conversion (a call of some 40
 * instructions): below 2^62 the hardware's 64-bit truncation; above, v is a whole number
 * with its ulp at least 2^10, so v 2^-10 is whole, below 2^61, and exact in 64 bits. */
static inline __int128 exact_to_int128(double v)
{
    if (fabs(v) < 0x1p62)
        return (__int128)(int64_t)v;
    return (__int128)(int64_t)(v * 0x1p-10) * 1024;
}

/* Sum over every rank's x[0..n) that does not depend on the grouping: each value is scaled
 * by a power of two (exact) so the largest magnitude anywhere is about 2^70, truncated to a
 * 128-bit integer and summed exactly. Values below 2^-70 of the largest lose their low bits;
 * the result is otherwise the correctly rounded sum, identical for any thread and rank
 * count. */
double exact_sum(const double *x, size_t n)
{
    double amax = 0.0;
    int nonfinite = 0;
#pragma omp parallel for reduction(max : amax) reduction(| : nonfinite) schedule(static) if(n >= SPH_PAR_MIN)
    for (size_t i = 0; i < n; i++) {
        double a = fabs(x[i]);
        if (!isfinite(x[i]))
            nonfinite |= x[i] != x[i] ? 2 : 1;
        else if (a > amax)
            amax = a;
    }
    nonfinite = (int)comm_max_d((double)nonfinite);
    if (nonfinite)
        return (nonfinite & 2) ? NAN : INFINITY;
    amax = comm_max_d(amax);
    if (amax == 0.0)
        return 0.0;
    int e;
    frexp(amax, &e);
    const double up = ldexp(1.0, 70 - e);
    __int128 total = 0;
#pragma omp parallel if(n >= SPH_PAR_MIN)
    {
        __int128 part = 0;
#pragma omp for schedule(static) nowait
        for (size_t i = 0; i < n; i++)
            part += exact_to_int128(x[i] * up);
#pragma omp critical(exact_sum_total)
        total += part; /* integer addition: the order does not matter */
    }
    int64_t mine[2] = {(int64_t)(total >> 64), (int64_t)(uint64_t)total}, *all = mine;
    const int P = comm_size();
    int64_t stackbuf[64];
    if (P > 1) {
        all = P <= 32 ? stackbuf : malloc(sizeof *all * 2 * (size_t)P);
        if (!all)
            return NAN; /* cannot happen in practice; NaN makes the failure visible */
        comm_allgather_l(mine, 2, all);
        total = 0;
        for (int r = 0; r < P; r++)
            total += (__int128)(((unsigned __int128)(uint64_t)all[2 * r] << 64) |
                                (uint64_t)all[2 * r + 1]);
        if (all != stackbuf)
            free(all);
    }
    return (double)total / up;
}

