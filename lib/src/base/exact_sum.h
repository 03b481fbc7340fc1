/* exact_sum: the one sum over particles that every log and check uses.
 *
 * Invariants:
 * - The result does not depend on the thread count, the rank count or how the particles
 *   are split between them: values are scaled by a power of two and summed as 128-bit
 *   integers, which add associatively.
 * - Collective under MPI: every rank calls it, with its own particles. */
#ifndef SPH_EXACT_SUM_H
#define SPH_EXACT_SUM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Sum of x[0..n) over every rank; NaN if any value is NaN, inf if any is infinite. */
double exact_sum(const double *x, size_t n);

#ifdef __cplusplus
}
#endif
#endif
