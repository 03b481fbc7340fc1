/* simd: the vector instruction sets the neighbour passes are compiled for, and which one runs.
 *
 * The passes that matter for speed (the summed density and the force passes of the schemes)
 * are compiled once per instruction set (physics/per_dimension_isa.inc): the x86-64
 * baseline (SSE2), AVX2 and AVX-512, each by a function-level target attribute, so the
 * library needs no -march flag and runs on any x86-64. SIMD_PICK chooses, at every call, the
 * widest the CPU has up to the cap.
 *
 * Invariants:
 * - Every ISA path evaluates each pair by the same IEEE operations in the same order: the
 *   library is built with -ffp-contract=off (no FMA contraction) and never reassociates, and
 *   add, multiply, divide and square root are correctly rounded at every width. Vectors run
 *   across the pairs of one particle, each particle's sums then added in candidate order,
 *   or across the particles of a row cluster (physics/cluster_loop.inc), each lane adding
 *   its own neighbours in candidate order. So every path gives the same bits
 *   (tests/test_simd.cpp runs scenes on each).
 * - simd_level() never exceeds what the CPU supports; simd_set_cap lowers it (the tests
 *   and the benchmark use it to run the narrower paths). */
#ifndef SPH_SIMD_H
#define SPH_SIMD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SIMD_BASE 0   /* the compiler's baseline (SSE2 on x86-64) */
#define SIMD_AVX2 1   /* 4 doubles */
#define SIMD_AVX512 2 /* 8 doubles */

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(SPH_NO_ISA_PATHS)
#define SIMD_ISA_PATHS 1
#else
#define SIMD_ISA_PATHS 0
#endif

/* The level the passes run at: the CPU's widest, capped by simd_set_cap (SIMD_AVX2 until
 * set: docs/RESULTS.md measured the AVX-512 paths slower). */
int simd_level(void);
/* Caps the level (SIMD_BASE .. SIMD_AVX512); returns the previous cap. Not thread-safe:
 * call it between runs, not during one. */
int simd_set_cap(int cap);
/* "base", "avx2" or "avx512". */
const char *simd_level_name(int level);

/* The bit k of the result is c[k] < s2 (false for NaN), for the 64 doubles at c: the
 * selection's one comparison per candidate, 2, 4 or 8 at a time. */
#if SIMD_ISA_PATHS
#include <immintrin.h>

static inline uint64_t simd_lt_word_base(const double *c, double s2)
{
    const __m128d s = _mm_set1_pd(s2);
    uint64_t w = 0;
    for (unsigned k = 0; k < 64; k += 2)
        w |= (uint64_t)_mm_movemask_pd(_mm_cmplt_pd(_mm_loadu_pd(c + k), s)) << k;
    return w;
}

__attribute__((target("avx2"))) static inline uint64_t simd_lt_word_avx2(const double *c,
                                                                          double s2)
{
    const __m256d s = _mm256_set1_pd(s2);
    uint64_t w = 0;
    for (unsigned k = 0; k < 64; k += 4)
        w |= (uint64_t)_mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(c + k), s, _CMP_LT_OQ))
             << k;
    return w;
}

__attribute__((target("avx512f"))) static inline uint64_t simd_lt_word_avx512(const double *c,
                                                                              double s2)
{
    const __m512d s = _mm512_set1_pd(s2);
    uint64_t w = 0;
    for (unsigned k = 0; k < 64; k += 8)
        w |= (uint64_t)_mm512_cmp_pd_mask(_mm512_loadu_pd(c + k), s, _CMP_LT_OQ) << k;
    return w;
}
#else
static inline uint64_t simd_lt_word_base(const double *c, double s2)
{
    uint64_t w = 0;
    for (unsigned k = 0; k < 64; k++)
        w |= (uint64_t)(c[k] < s2) << k;
    return w;
}
#endif

/* The lanes of a vector of SIMD_LANES doubles with a < s (false for NaN), as the bits of
 * the result: the lane clusters' test (physics/density_loops.inc). Macros, so that a
 * 32- or 64-byte vector never crosses a function of another instruction set. */
#if SIMD_ISA_PATHS
#define simd_lt_bits_base(a, s)                                                                  \
    ((unsigned)_mm_movemask_pd(_mm_cmplt_pd((__m128d)(a), _mm_set1_pd(s))))
#define simd_lt_bits_avx2(a, s)                                                                  \
    ((unsigned)_mm256_movemask_pd(_mm256_cmp_pd((__m256d)(a), _mm256_set1_pd(s), _CMP_LT_OQ)))
#define simd_lt_bits_avx512(a, s)                                                                \
    ((unsigned)_mm512_cmp_pd_mask((__m512d)(a), _mm512_set1_pd(s), _CMP_LT_OQ))
#else
#define simd_lt_bits_base(a, s) ((unsigned)((a)[0] < (s)) | ((unsigned)((a)[1] < (s)) << 1))
#endif

/* For the loops that add terms in order: GCC would otherwise vectorise such a sum as an
 * in-order (fold-left) reduction, lane by lane, which keeps the bits but is many times
 * slower than the scalar loop. Used with noinline, on a function of its own. */
#if defined(__GNUC__) && !defined(__clang__)
#define SIMD_IN_ORDER __attribute__((noinline, optimize("no-tree-vectorize")))
#else
#define SIMD_IN_ORDER __attribute__((noinline))
#endif

#if SIMD_ISA_PATHS
/* The instantiation of fn for the running level (fn, fn_avx2, fn_avx512). */
#define SIMD_PICK(fn)                                                                            \
    (simd_level() >= SIMD_AVX512 ? fn##_avx512 : simd_level() >= SIMD_AVX2 ? fn##_avx2 : fn)
#else
#define SIMD_PICK(fn) fn
#endif

#ifdef __cplusplus
}
#endif
#endif
