/* scene/dump: the resolved scene as YAML (scene_dump), every key with a comment saying where
 * its value came from (file:LINE, default, set, derived), and the YAML names of the enums.
 *
 * Invariants:
 * - The dump re-reads to an identical scene: numbers in their shortest exact form, strings
 *   double-quoted and escaped, keys in the order of the key table.
 * - Only reads the scene; out of memory gives NULL, never a partial text. */
#include "scene/scene.h"

#include <stdio.h>
#include <string.h>

#include "base/strbuf.h"
#include "scene/keys.h"

/* The value of key d at base as YAML flow text. */
static void value_text(char *out, size_t n, const key_def *d, const void *base, int dim)
{
    const char *p = (const char *)base + d->off;
    switch (d->type) {
    case KT_BOOL: {
        int b;
        memcpy(&b, p, sizeof b);
        snprintf(out, n, "%s", b ? "true" : "false");
        return;
    }
    case KT_INT:
        if (d->flags & KF_UNSIGNED) {
            unsigned long u;
            memcpy(&u, p, sizeof u);
            snprintf(out, n, "%lu", u);
        } else if (d->size == sizeof(int)) {
            int i;
            memcpy(&i, p, sizeof i);
            snprintf(out, n, "%d", i);
        } else {
            long l;
            memcpy(&l, p, sizeof l);
            snprintf(out, n, "%ld", l);
        }
        return;
    case KT_DOUBLE: {
        double v;
        memcpy(&v, p, sizeof v);
        fmt_num(out, n, v);
        return;
    }
    case KT_STRING: { /* double-quoted: any text reads back as the same string */
        size_t used = 0;
        if (n < 4)
            return;
        out[used++] = '"';
        for (const char *t = p; *t && used + 6 < n; t++) {
            unsigned char ch = (unsigned char)*t;
            if (ch == '"' || ch == '\\') {
                out[used++] = '\\';
                out[used++] = (char)ch;
            } else if (ch < 0x20) {
                used += (size_t)snprintf(out + used, n - used, "\\x%02x", ch);
            } else {
                out[used++] = (char)ch;
            }
        }
        out[used++] = '"';
        out[used] = '\0';
        return;
    }
    case KT_ENUM: {
        int i;
        memcpy(&i, p, sizeof i);
        int cnt = 0;
        while (d->names[cnt])
            cnt++;
        snprintf(out, n, "%s", (unsigned)i < (unsigned)cnt ? d->names[i] : "unknown");
        return;
    }
    case KT_VEC: {
        double v[3];
        memcpy(v, p, sizeof v);
        fmt_vec(out, n, v, dim);
        return;
    }
    case KT_NAMES: {
        int cnt;
        size_t used = 0;
        memcpy(&cnt, (const char *)base + d->off2, sizeof cnt);
        used += (size_t)snprintf(out, n, "[");
        for (int i = 0; i < cnt && used < n; i++)
            used += (size_t)snprintf(out + used, n - used, "%s%s", i ? ", " : "",
                                     p + (size_t)i * FIELD_NAME_LEN);
        if (used < n)
            snprintf(out + used, n - used, "]");
        return;
    }
    case KT_LIST: out[0] = '\0'; return;
    }
}

static void prov_text(char *out, size_t n, const prov *pp, int derived)
{
    switch (pp->src) {
    case SRC_FILE: snprintf(out, n, "file:%d%s", pp->line, derived ? ", derived" : ""); break;
    case SRC_SET: snprintf(out, n, "set"); break;
    case SRC_DEFAULT: snprintf(out, n, "default%s", derived ? ", derived" : ""); break;
    default: snprintf(out, n, "missing (required)"); break;
    }
}

/* Whether top key i's value was computed by scene_finalize rather than given. */
static int is_derived(const scene *s, const scene_priv *pv, int i)
{
    const key_def *d = &top_keys[i];
    if (strcmp(d->path, "kernel.h") == 0)
        return !(pv->h_given > 0.0) && s->h > 0.0;
    if (strcmp(d->path, "scheme.sound_speed") == 0)
        return !(pv->c0_given > 0.0);
    if (d->flags & KF_DERIVED)
        return pv->top[i].src == SRC_DEFAULT;
    return 0;
}

/* Top key i, and for a list every item's keys, each line with its provenance. */
static void dump_key(strbuf *b, const scene *s, const scene_priv *pv, int i)
{
    const key_def *d = &top_keys[i];
    char val[1024], pr[64];
    prov_text(pr, sizeof pr, &pv->top[i], is_derived(s, pv, i));
    if (d->type != KT_LIST) {
        value_text(val, sizeof val, d, s, s->dim);
        sb_printf(b, "  %s: %s  # %s\n", leaf_name(d->path), val, pr);
        return;
    }
    const list_def *L = d->list;
    int n = count_of(s, L);
    if (n == 0) {
        sb_printf(b, "  %s: []  # %s\n", leaf_name(d->path), pr);
        return;
    }
    sb_printf(b, "  %s:  # %s\n", leaf_name(d->path), pr);
    for (int k = 0; k < n; k++)
        for (int j = 0; j < L->nkeys; j++) {
            value_text(val, sizeof val, &L->keys[j], item_cptr(s, L, k), s->dim);
            prov_text(pr, sizeof pr, &pv->item[L->id][k][j], 0);
            sb_printf(b, "    %s %s: %s  # %s\n", j == 0 ? "-" : " ", L->keys[j].path, val,
                      pr);
        }
}

char *scene_dump(const scene *s)
{
    const scene_priv *pv = s->priv;
    strbuf b = STRBUF_INIT;
    if (!pv)
        return NULL;
    /* The dump is re-read (restarts keep it in snapshots): a control character in the
     * file name must not end the comment line. */
    char from[sizeof s->file];
    size_t k = 0;
    for (; s->file[k] && k + 1 < sizeof from; k++)
        from[k] = (unsigned char)s->file[k] < 0x20 ? '?' : s->file[k];
    from[k] = '\0';
    sb_printf(&b, "# resolved scene '%s' (from %s)\n", s->name, from);
    sb_printf(&b, "# each key: its value, then where it came from: file:LINE, default or set\n");
    for (int sec = 0; sec < N_SECTIONS; sec++) {
        sb_printf(&b, "%s:\n", sections[sec].name);
        for (int i = 0; i < N_TOP; i++)
            if (section_of(top_keys[i].path) == sec)
                dump_key(&b, s, pv, i);
    }
    return sb_take(&b);
}

const char *scene_kernel_name(kernel_kind k)
{
    return (unsigned)k < KERNEL_COUNT ? kernel_names[k] : "unknown";
}

const char *scene_scheme_name(scene_scheme s)
{
    return s >= 0 && s < SCHEME_COUNT ? scheme_names[s] : "?";
}

const char *scene_integrator_name(scene_integrator i)
{
    return (unsigned)i < INTEG_COUNT ? integrator_names[i] : "unknown";
}

