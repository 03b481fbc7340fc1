/* strbuf: a growing text buffer for the modules that write text (the resolved scene, the
 * XDMF series, the key table, `sph info`).
 *
 * Invariants:
 * - p is nul-terminated whenever it is not NULL; len excludes the nul.
 * - A failed allocation sticks: later appends do nothing and `failed` stays set, so a
 *   writer checks once at the end instead of after every append. */
#ifndef SPH_STRBUF_H
#define SPH_STRBUF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct strbuf {
    char *p;
    size_t len, cap;
    int failed;
} strbuf;

#define STRBUF_INIT {NULL, 0, 0, 0}

/* Append printf-formatted text. */
void sb_printf(strbuf *b, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Append s with XML's five special characters escaped. */
void sb_xml(strbuf *b, const char *s);
/* The text, handed to the caller (free it), or NULL when an append failed; b is reset. */
char *sb_take(strbuf *b);
void sb_free(strbuf *b);

#ifdef __cplusplus
}
#endif
#endif
