/* per_dimension_isa.inc: physics/per_dimension.inc once per instruction set (base/simd.h):
 * includes PER_DIM_FILE per dimension and ISA with DIM, NB(name) and SIMD_FN (the function
 * attribute that compiles a function for the ISA) and SIMD_LT_WORD (base/simd.h's comparison
 * for it) and SIMD_LANES (the doubles in one of its vectors) defined:
 *   name##_2d, name##_3d               the compiler's baseline, SIMD_FN empty
 *   name##_2d_avx2, name##_3d_avx2     target("avx2")
 *   name##_2d_avx512, name##_3d_avx512 target("avx512f")
 * A caller runs SIMD_PICK(name##_3d)(...). Only the ISA's own instructions change: the
 * operations of each pair are the same (base/simd.h, invariants). PER_DIM_FILE is undefined
 * at the end. */
#include "base/simd.h"

#define SIMD_FN
#define SIMD_LT_WORD simd_lt_word_base
#define SIMD_LANES 2
#define SIMD_LT_BITS simd_lt_bits_base
#define DIM 2
#define NB(name) name##_2d
#include PER_DIM_FILE
#undef DIM
#undef NB
#define DIM 3
#define NB(name) name##_3d
#include PER_DIM_FILE
#undef DIM
#undef NB
#undef SIMD_FN
#undef SIMD_LT_WORD
#undef SIMD_LANES
#undef SIMD_LT_BITS

#if SIMD_ISA_PATHS
#define SIMD_FN __attribute__((target("avx2")))
#define SIMD_LT_WORD simd_lt_word_avx2
#define SIMD_LANES 4
#define SIMD_LT_BITS simd_lt_bits_avx2
#define DIM 2
#define NB(name) name##_2d_avx2
#include PER_DIM_FILE
#undef DIM
#undef NB
#define DIM 3
#define NB(name) name##_3d_avx2
#include PER_DIM_FILE
#undef DIM
#undef NB
#undef SIMD_FN
#undef SIMD_LT_WORD
#undef SIMD_LANES
#undef SIMD_LT_BITS

#define SIMD_FN __attribute__((target("avx512f")))
#define SIMD_LT_WORD simd_lt_word_avx512
#define SIMD_LANES 8
#define SIMD_LT_BITS simd_lt_bits_avx512
#define DIM 2
#define NB(name) name##_2d_avx512
#include PER_DIM_FILE
#undef DIM
#undef NB
#define DIM 3
#define NB(name) name##_3d_avx512
#include PER_DIM_FILE
#undef DIM
#undef NB
#undef SIMD_FN
#undef SIMD_LT_WORD
#undef SIMD_LANES
#undef SIMD_LT_BITS
#endif

#undef PER_DIM_FILE
