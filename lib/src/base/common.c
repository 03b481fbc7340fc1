/* common: see common.h. */
#include "base/common.h"

#include <time.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

sph_status err_set(sph_error *err, sph_status code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

int size_mul(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > SIZE_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

void *aligned_calloc(size_t n)
{
    if (n == 0 || n > SIZE_MAX - SPH_ALIGN)
        return NULL;
    size_t rounded = (n + SPH_ALIGN - 1) / SPH_ALIGN * SPH_ALIGN;
    void *p = aligned_alloc(SPH_ALIGN, rounded);
    if (p)
        memset(p, 0, rounded);
    return p;
}

void aligned_free(void *p) { free(p); }

char *str_dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

uint64_t hash_fnv1a64(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 14695981039346656037ull; /* the FNV offset basis */
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ull; /* the FNV prime */
    }
    return h;
}
