/* common: small shared helpers for every module: error text, checked sizes, aligned
 * allocation, the restrict spelling that C and C++ (tests) both accept.
 *
 * Invariants: no function here exits or aborts; allocation helpers return NULL on overflow
 * or exhaustion and leave the caller to report it. */
#ifndef SPH_COMMON_H
#define SPH_COMMON_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include "sph/sph.h"

#ifdef __cplusplus
#define SPH_RESTRICT __restrict__
extern "C" {
#else
#define SPH_RESTRICT restrict
#endif

#define SPH_ALIGN 64
/* Loops over fewer elements than this run on one thread: a parallel region costs a few
 * microseconds, and far more when the cores are shared with other work (a waiting thread
 * spins or sleeps through the barrier). Results do not depend on it. */
#define SPH_PAR_MIN 8192
#define SPH_PAR_MIN_PAIRS 2048 /* pair loops do ~100x more work per element */
#define SPH_ERRMSG_LEN 1024

/* An error slot carried by every handle-like object. */
typedef struct sph_error {
    char msg[SPH_ERRMSG_LEN];
} sph_error;

/* Formats msg into err (if non-NULL) and returns code; lets callers write
 * `return err_set(err, SPH_ERR_INPUT, "...")`. */
sph_status err_set(sph_error *err, sph_status code, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* a*b with overflow check; returns 0 on overflow. */
int size_mul(size_t a, size_t b, size_t *out);

/* 64-byte aligned allocation of n bytes (n rounded up to the alignment), zero-filled.
 * NULL on failure or n == 0. */
void *aligned_calloc(size_t n);
void aligned_free(void *p);

/* Monotonic wall-clock seconds (stage timers, progress). */
double now_seconds(void);

/* Duplicate a string with malloc (NULL on failure). */
char *str_dup(const char *s);

/* FNV-1a, 64 bits, of n bytes: the scene hash of a snapshot. It guards against accidents (a
 * corrupted or swapped scene text, a restart with another scene), not against forgery, and
 * for that a 64-bit hash of a few kilobytes of text is ample: two different scenes collide
 * with probability ~2^-64. It is short, stable across platforms and needs no library. */
uint64_t hash_fnv1a64(const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
