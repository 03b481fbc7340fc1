/* per_dimension.inc: includes the file named by PER_DIM_FILE twice, once per dimension,
 * with DIM (2, then 3) and NB(name) (name##_2d, then name##_3d) defined: the way every
 * neighbour pass is specialised per dimension at compile time. SIMD_FN (the instruction
 * set attribute of physics/per_dimension_isa.inc) is empty here, SIMD_LT_WORD the
 * baseline's. PER_DIM_FILE is undefined
 * at the end. */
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
#undef PER_DIM_FILE
