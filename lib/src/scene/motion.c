/* motion: see motion.h. */
#include "scene/motion.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/keys.h"
#include "scene/timefn.h"

_Static_assert(FORCE_CONSTANT == 0 && FORCE_SINE == 1 && FORCE_RAMP == 2,
               "scene/timefn.h: the kinds");

static void rotation(const double k[3], double th, double R[3][3])
{
    const double c = cos(th), s = sin(th), u = 1.0 - c;
    R[0][0] = c + k[0] * k[0] * u;
    R[0][1] = k[0] * k[1] * u - k[2] * s;
    R[0][2] = k[0] * k[2] * u + k[1] * s;
    R[1][0] = k[1] * k[0] * u + k[2] * s;
    R[1][1] = c + k[1] * k[1] * u;
    R[1][2] = k[1] * k[2] * u - k[0] * s;
    R[2][0] = k[2] * k[0] * u - k[1] * s;
    R[2][1] = k[2] * k[1] * u + k[0] * s;
    R[2][2] = c + k[2] * k[2] * u;
}

/* Linear interpolation in the table at s (held at the ends; at rest outside). */
static void table_eval(const scene_motion_table *tb, double s, motion_state *st)
{
    if (!tb || tb->n < 1 || s <= tb->t[0])
        return;
    int lo = 0, hi = tb->n - 1;
    if (s >= tb->t[hi]) {
        for (int k = 0; k < 3; k++)
            st->d[k] = tb->d[3 * hi + k];
        st->theta = tb->angle ? tb->angle[hi] : 0.0;
        return;
    }
    while (hi - lo > 1) { /* t[lo] <= s < t[hi] */
        const int mid = lo + (hi - lo) / 2;
        if (tb->t[mid] <= s)
            lo = mid;
        else
            hi = mid;
    }
    const double dt = tb->t[hi] - tb->t[lo], w = (s - tb->t[lo]) / dt;
    for (int k = 0; k < 3; k++) {
        const double a = tb->d[3 * lo + k], b = tb->d[3 * hi + k];
        st->d[k] = a + w * (b - a);
        st->v[k] = (b - a) / dt;
    }
    if (tb->angle) {
        const double a = tb->angle[lo], b = tb->angle[hi];
        st->theta = a + w * (b - a);
        st->omega = (b - a) / dt;
    }
}

void motion_eval(const scene_motion *m, double t, motion_state *st)
{
    memset(st, 0, sizeof *st);
    for (int k = 0; k < 3; k++) {
        st->axis[k] = m->axis[k];
        st->pivot[k] = m->pivot[k];
    }
    const double s = t - m->start;
    if (s > 0.0) {
        if (m->kind == MOTION_TABLE)
            table_eval(m->table, s, st);
        else {
            double f[4];
            if (m->kind == MOTION_SINE) { /* displacement A (f - f(0)) */
                timefn_eval(FORCE_SINE, m->frequency, m->phase, 0.0, s, f);
                const double f0 = sin(m->phase);
                for (int k = 0; k < 3; k++) {
                    st->d[k] = m->amplitude[k] * (f[1] - f0);
                    st->v[k] = m->amplitude[k] * f[2];
                    st->a[k] = m->amplitude[k] * f[3];
                }
                st->theta = m->angle_amplitude * (f[1] - f0);
                st->omega = m->angle_amplitude * f[2];
                st->alpha = m->angle_amplitude * f[3];
            } else { /* ramp: velocity V f, displacement V F */
                timefn_eval(FORCE_RAMP, 0.0, 0.0, m->ramp_time, s, f);
                for (int k = 0; k < 3; k++) {
                    st->d[k] = m->velocity[k] * f[0];
                    st->v[k] = m->velocity[k] * f[1];
                    st->a[k] = m->velocity[k] * f[2];
                }
                st->theta = m->angular_speed * f[0];
                st->omega = m->angular_speed * f[1];
                st->alpha = m->angular_speed * f[2];
            }
        }
    }
    rotation(st->axis, st->theta, st->R);
}

void motion_point(const motion_state *st, const double p[3], double x[3], double v[3],
                  double a[3])
{
    double r[3], kr[3], wr[3], wwr[3];
    for (int k = 0; k < 3; k++)
        r[k] = 0.0;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            r[i] += st->R[i][k] * (p[k] - st->pivot[k]); /* x - pivot - d */
    const double *ax = st->axis, w = st->omega;
    kr[0] = ax[1] * r[2] - ax[2] * r[1];
    kr[1] = ax[2] * r[0] - ax[0] * r[2];
    kr[2] = ax[0] * r[1] - ax[1] * r[0];
    for (int k = 0; k < 3; k++)
        wr[k] = w * kr[k];
    wwr[0] = w * (ax[1] * wr[2] - ax[2] * wr[1]);
    wwr[1] = w * (ax[2] * wr[0] - ax[0] * wr[2]);
    wwr[2] = w * (ax[0] * wr[1] - ax[1] * wr[0]);
    for (int k = 0; k < 3; k++) {
        if (x)
            x[k] = st->pivot[k] + st->d[k] + r[k];
        if (v)
            v[k] = st->v[k] + wr[k];
        if (a)
            a[k] = st->a[k] + st->alpha * kr[k] + wwr[k];
    }
}

void motion_to_body(const motion_state *st, const double x[3], double p[3])
{
    for (int k = 0; k < 3; k++)
        p[k] = st->pivot[k];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) /* R^T */
            p[i] += st->R[k][i] * (x[k] - st->pivot[k] - st->d[k]);
}

void motion_pose(const scene_motion *m, double t, double x0[3], double R[3][3])
{
    motion_state st;
    motion_eval(m, t, &st);
    const double zero[3] = {0, 0, 0};
    motion_point(&st, zero, x0, NULL, NULL);
    memcpy(R, st.R, sizeof st.R);
}

int motion_of(const scene *sc, int obstacle, int solid)
{
    for (int k = 0; k < sc->nmotions; k++)
        if ((solid >= 0 && sc->motions[k].solid == solid) ||
            (solid < 0 && obstacle >= 0 && sc->motions[k].obstacle == obstacle))
            return k;
    return -1;
}

/* ---- checks and tables -------------------------------------------------------------- */

static void table_free(scene_motion_table *tb)
{
    if (!tb)
        return;
    free(tb->t);
    free(tb->d);
    free(tb->angle);
    free(tb);
}

void scene_motions_free(scene *s)
{
    for (int k = 0; k < s->nmotions; k++) {
        table_free(s->motions[k].table);
        s->motions[k].table = NULL;
    }
}

/* Reads "t, x, y[, z][, angle]" rows (a first line that is not numbers is a header; blank
 * lines and lines starting with '#' are skipped). */
static sph_status read_table(scene *s, int k, const char *path, sph_error *err)
{
    scene_motion *m = &s->motions[k];
    FILE *fp = fopen(path, "r");
    if (!fp)
        return err_set(err, SPH_ERR_INPUT, "cannot open '%s': %s", path, strerror(errno));
    scene_motion_table *tb = calloc(1, sizeof *tb);
    int cap = 0, lineno = 0, seen = 0;
    char line[1024];
    sph_status st = tb ? SPH_OK : err_set(err, SPH_ERR_RUNTIME, "out of memory (motion table)");
    while (st == SPH_OK && fgets(line, sizeof line, fp)) {
        lineno++;
        const size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            st = err_set(err, SPH_ERR_INPUT, "%s:%d: the line is longer than %d characters",
                         path, lineno, (int)sizeof line - 2);
            break;
        }
        char *c = line;
        while (*c == ' ' || *c == '\t')
            c++;
        if (*c == '\n' || *c == '\r' || *c == '\0' || *c == '#')
            continue;
        double v[6];
        int nv = 0, bad = 0;
        char *q = c;
        while (!bad) {
            char *end;
            errno = 0;
            double x = strtod(q, &end);
            if (end == q || errno == ERANGE || !isfinite(x)) {
                bad = 1;
                break;
            }
            if (nv == 6) {
                bad = 2;
                break;
            }
            v[nv++] = x;
            while (*end == ' ' || *end == '\t')
                end++;
            if (*end == ',') {
                q = end + 1;
                continue;
            }
            if (*end == '\n' || *end == '\r' || *end == '\0')
                break;
            bad = 1;
        }
        if (bad && !seen && nv == 0) { /* a header */
            seen = 1;
            continue;
        }
        seen = 1;
        const int cols = nv - 1;
        if (bad || cols < s->dim || cols > s->dim + 1) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s:%d: a row is t, x, y%s[, angle]: %d numbers in %dD (give %d or %d)",
                         path, lineno, s->dim == 3 ? ", z" : "", bad == 2 ? 7 : nv, s->dim,
                         s->dim + 1, s->dim + 2);
            break;
        }
        if (tb->n == 0)
            tb->cols = cols;
        else if (cols != tb->cols) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s:%d: this row has %d columns after t, the first had %d", path,
                         lineno, cols, tb->cols);
            break;
        }
        if (tb->n == 0 && v[0] != 0.0) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s:%d: the first row's time is %g s; it must be 0 (the motion's start)",
                         path, lineno, v[0]);
            break;
        }
        if (tb->n > 0 && !(v[0] > tb->t[tb->n - 1])) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s:%d: time %.17g s is not above the previous row's %.17g s (times "
                         "must increase)",
                         path, lineno, v[0], tb->t[tb->n - 1]);
            break;
        }
        if (tb->n >= SCENE_MAX_MOTION_ROWS) {
            st = err_set(err, SPH_ERR_INPUT, "%s:%d: more than %d rows (the limit of a motion table)",
                         path, lineno, SCENE_MAX_MOTION_ROWS);
            break;
        }
        if (tb->n == cap) {
            cap = cap ? 2 * cap : 64;
            double *t = realloc(tb->t, (size_t)cap * sizeof *t);
            if (t)
                tb->t = t;
            double *d = t ? realloc(tb->d, (size_t)cap * 3 * sizeof *d) : NULL;
            if (d)
                tb->d = d;
            double *a = d ? realloc(tb->angle, (size_t)cap * sizeof *a) : NULL;
            if (a)
                tb->angle = a;
            if (!a) {
                st = err_set(err, SPH_ERR_RUNTIME, "out of memory (motion table %s)", path);
                break;
            }
        }
        tb->t[tb->n] = v[0];
        for (int j = 0; j < 3; j++)
            tb->d[3 * tb->n + j] = j < s->dim ? v[1 + j] : 0.0;
        tb->angle[tb->n] = cols > s->dim ? v[1 + s->dim] : 0.0;
        if (tb->n == 0 && (v[1] != 0.0 || v[2] != 0.0 || (cols > 2 && v[3] != 0.0) ||
                           (cols > s->dim && v[1 + s->dim] != 0.0))) {
            st = err_set(err, SPH_ERR_INPUT,
                         "%s:%d: the first row must be at rest in the built position (zero "
                         "displacement and angle)",
                         path, lineno);
            break;
        }
        tb->n++;
    }
    if (st == SPH_OK && ferror(fp))
        st = err_set(err, SPH_ERR_INPUT, "%s: read error", path);
    if (st == SPH_OK && tb->n < 2)
        st = err_set(err, SPH_ERR_INPUT, "%s: a motion table needs at least 2 rows (it has %d)",
                     path, tb->n);
    fclose(fp);
    if (st == SPH_OK && tb->cols == s->dim) {
        free(tb->angle);
        tb->angle = NULL;
    }
    if (st != SPH_OK)
        table_free(tb);
    else
        m->table = tb;
    return st;
}

sph_status scene_motions_finalize(scene *s, sph_error *err)
{
    scene_motions_free(s);
    sph_status st;
    for (int k = 0; k < s->nmotions; k++) {
        scene_motion *m = &s->motions[k];
        if (s->nperiodic > 0)
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "kind", err,
                               "moving bodies are not supported with domain.periodic");
        if ((m->obstacle >= 0) == (m->solid >= 0))
            return scene_fail_item(s, &motion_list, "boundary.motions", k, m->solid >= 0 ? "solid" : "obstacle", err,
                               "give exactly one of obstacle and solid (obstacle %d, solid %d)",
                               m->obstacle, m->solid);
        if (m->obstacle >= s->nobstacles)
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "obstacle", err,
                               "obstacle %d does not exist (boundary.obstacles has %d)",
                               m->obstacle, s->nobstacles);
        if (m->solid >= s->nsolids)
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "solid", err, "solid %d does not exist (boundary.solids has %d)",
                               m->solid, s->nsolids);
        for (int q = 0; q < k; q++)
            if ((m->obstacle >= 0 && s->motions[q].obstacle == m->obstacle) ||
                (m->solid >= 0 && s->motions[q].solid == m->solid))
                return scene_fail_item(s, &motion_list, "boundary.motions", k, m->solid >= 0 ? "solid" : "obstacle", err,
                                   "the body already moves by boundary.motions.%d", q);
        if (m->kind == MOTION_SINE && !(m->frequency > 0.0))
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "frequency", err, "a sine motion needs a frequency above 0");
        if (m->kind == MOTION_RAMP && !(m->ramp_time > 0.0))
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "ramp_time", err, "a ramp motion needs a ramp_time above 0");
        if (m->kind == MOTION_TABLE && !m->file[0])
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "file", err, "a table motion needs a file");
        if (m->kind != MOTION_TABLE && m->file[0])
            return scene_fail_item(s, &motion_list, "boundary.motions", k, "file", err, "only a table motion reads a file (kind is %s)",
                               m->kind == MOTION_SINE ? "sine" : "ramp");
        if (s->dim == 2) {
            m->axis[0] = m->axis[1] = 0.0;
            m->axis[2] = 1.0;
            m->pivot[2] = m->amplitude[2] = m->velocity[2] = 0.0;
        } else {
            const double nn = sqrt(m->axis[0] * m->axis[0] + m->axis[1] * m->axis[1] +
                                   m->axis[2] * m->axis[2]);
            if (!(nn > 0.0))
                return scene_fail_item(s, &motion_list, "boundary.motions", k, "axis", err, "the rotation axis has zero length");
            for (int q = 0; q < 3; q++)
                m->axis[q] /= nn;
        }
        if (m->kind == MOTION_TABLE) {
            char path[1024];
            const char *slash = strrchr(s->file, '/');
            if (m->file[0] == '/' || !slash)
                snprintf(path, sizeof path, "%s", m->file);
            else
                snprintf(path, sizeof path, "%.*s/%s", (int)(slash - s->file), s->file, m->file);
            /* The key keeps the absolute path (as an STL shape's does): the resolved scene
             * (a snapshot's) then finds the table wherever it is read from. */
            char full[PATH_MAX];
            if (!realpath(path, full))
                return scene_fail_item(s, &motion_list, "boundary.motions", k, "file", err, "cannot open '%s': %s", path,
                                   strerror(errno));
            if (strlen(full) >= sizeof m->file)
                return scene_fail_item(s, &motion_list, "boundary.motions", k, "file", err,
                                   "the table's absolute path '%s' is longer than %zu characters",
                                   full, sizeof m->file - 1);
            memcpy(m->file, full, strlen(full) + 1);
            if ((st = read_table(s, k, full, err)) != SPH_OK) {
                if (st != SPH_ERR_INPUT)
                    return st;
                char what[SPH_ERRMSG_LEN]; /* the CSV's FILE:LINE, after the scene's */
                snprintf(what, sizeof what, "%s", err->msg);
                return scene_fail_item(s, &motion_list, "boundary.motions", k, "file", err, "%s", what);
            }
        }
    }
    return SPH_OK;
}
