/* digest: see digest.h. */
#define _POSIX_C_SOURCE 200809L
#include "io/digest.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "base/comm.h"

static const char magic[] = "libsph-snapshot 1\n";

static uint64_t hash64(const void *p, size_t n) { return (uint64_t)XXH3_64bits(p, n); }

void io_seal_format(const io_seal *s, unsigned char out[IO_USERBLOCK])
{
    char *t = (char *)out;
    memset(out, 0, IO_USERBLOCK);
    int n = snprintf(t, IO_USERBLOCK,
                     "%ssize %" PRIu64 "\ndigest xxh3-64/%zu %016" PRIx64 "\nstep %ld\n"
                     "time %.17g\nparticle_count %" PRId64 "\ncheckpoint %d\n",
                     magic, s->size, IO_DIGEST_BLOCK, s->digest, s->step, s->time,
                     s->particle_count, s->checkpoint ? 1 : 0);
    if (n > 0 && n < IO_USERBLOCK - 32)
        snprintf(t + n, (size_t)(IO_USERBLOCK - n), "header %016" PRIx64 "\n",
                 hash64(t, (size_t)n));
}

/* The combination of the block hashes (see digest.h): hashes fed, little-endian, to one
 * streaming XXH3 state. */
static void combine_add(XXH3_state_t *c, uint64_t h)
{
    unsigned char b[8];
    for (int k = 0; k < 8; k++)
        b[k] = (unsigned char)(h >> (8 * k));
    XXH3_64bits_update(c, b, sizeof b);
}

static size_t block_count(uint64_t body)
{
    return (size_t)((body + IO_DIGEST_BLOCK - 1) / IO_DIGEST_BLOCK);
}

uint64_t io_digest_memory(const void *body, size_t len)
{
    XXH3_state_t c;
    XXH3_64bits_reset(&c);
    for (size_t off = 0; off < len; off += IO_DIGEST_BLOCK) {
        const size_t k = len - off < IO_DIGEST_BLOCK ? len - off : IO_DIGEST_BLOCK;
        combine_add(&c, hash64((const char *)body + off, k));
    }
    return (uint64_t)XXH3_64bits_digest(&c);
}

/* One "key value" line of the seal at *p; advances *p past it. */
static int take_line(const char **p, const char *key, const char **value, size_t *len)
{
    const size_t k = strlen(key);
    if (strncmp(*p, key, k) != 0 || (*p)[k] != ' ')
        return 0;
    const char *v = *p + k + 1, *nl = strchr(v, '\n');
    if (!nl || nl == v)
        return 0;
    *value = v;
    *len = (size_t)(nl - v);
    *p = nl + 1;
    return 1;
}

static int parse_u64(const char *v, size_t n, int base, uint64_t *out)
{
    char buf[32];
    if (n == 0 || n >= sizeof buf)
        return 0;
    memcpy(buf, v, n);
    buf[n] = '\0';
    for (size_t i = 0; i < n; i++)
        if (!(base == 16 ? (buf[i] >= '0' && buf[i] <= '9') || (buf[i] >= 'a' && buf[i] <= 'f')
                         : buf[i] >= '0' && buf[i] <= '9'))
            return 0;
    errno = 0;
    char *end;
    unsigned long long x = strtoull(buf, &end, base);
    if (errno || *end)
        return 0;
    *out = (uint64_t)x;
    return 1;
}

/* Parse the user block text; 0 with *what set when it is not a well-formed seal. */
static int parse_seal(const char *t, io_seal *s, const char **what)
{
    const char *p = t + strlen(magic), *v;
    size_t n;
    uint64_t x;
    char buf[40];
    *what = "malformed seal";
    if (!take_line(&p, "size", &v, &n) || !parse_u64(v, n, 10, &s->size))
        return (*what = "seal: bad size line", 0);
    char want[32];
    snprintf(want, sizeof want, "xxh3-64/%zu ", IO_DIGEST_BLOCK);
    if (!take_line(&p, "digest", &v, &n) || n != strlen(want) + 16 ||
        strncmp(v, want, strlen(want)) != 0 || !parse_u64(v + strlen(want), 16, 16, &s->digest))
        return (*what = "seal: bad digest line", 0);
    if (!take_line(&p, "step", &v, &n) || !parse_u64(v, n, 10, &x) || x > (uint64_t)INT64_MAX / 2)
        return (*what = "seal: bad step line", 0);
    s->step = (long)x;
    if (!take_line(&p, "time", &v, &n) || n >= sizeof buf)
        return (*what = "seal: bad time line", 0);
    memcpy(buf, v, n);
    buf[n] = '\0';
    char *end;
    s->time = strtod(buf, &end);
    if (*end || !isfinite(s->time) || s->time < 0)
        return (*what = "seal: bad time line", 0);
    if (!take_line(&p, "particle_count", &v, &n) || !parse_u64(v, n, 10, &x) ||
        x > (uint64_t)INT64_MAX / 2)
        return (*what = "seal: bad particle_count line", 0);
    s->particle_count = (int64_t)x;
    if (!take_line(&p, "checkpoint", &v, &n) || n != 1 || (v[0] != '0' && v[0] != '1'))
        return (*what = "seal: bad checkpoint line", 0);
    s->checkpoint = v[0] == '1';
    const size_t before = (size_t)(p - t);
    if (!take_line(&p, "header", &v, &n) || !parse_u64(v, n, 16, &x) || n != 16)
        return (*what = "seal: bad header line", 0);
    if (x != hash64(t, before))
        return (*what = "seal: the header hash does not match (the user block is damaged)", 0);
    return 1;
}

sph_status io_seal_read(const char *path, io_seal *s, int *sealed, sph_error *err)
{
    memset(s, 0, sizeof *s);
    *sealed = 0;
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return err_set(err, SPH_ERR_INPUT, "cannot open %s: %s", path, strerror(errno));
    struct stat sb;
    char t[IO_USERBLOCK + 1];
    ssize_t got = 0;
    if (fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode))
        got = pread(fd, t, IO_USERBLOCK, 0);
    else
        got = -2;
    const int e = errno;
    close(fd);
    if (got == -2)
        return err_set(err, SPH_ERR_INPUT, "%s: not a regular file", path);
    if (got < 0)
        return err_set(err, SPH_ERR_INPUT, "cannot read %s: %s", path, strerror(e));
    t[got] = '\0';
    if ((size_t)got < sizeof magic - 1 || memcmp(t, magic, sizeof magic - 1) != 0)
        return SPH_OK; /* not sealed */
    *sealed = 1;
    const char *what;
    if (got < IO_USERBLOCK || !parse_seal(t, s, &what))
        return err_set(err, SPH_ERR_INPUT, "%s: %s", path,
                       got < IO_USERBLOCK ? "the file ends inside its seal" : what);
    if ((uint64_t)sb.st_size != s->size)
        return err_set(err, SPH_ERR_INPUT,
                       "%s: the file holds %lld bytes, its seal says %" PRIu64
                       " (truncated or appended to)", path, (long long)sb.st_size, s->size);
    if (s->size < IO_USERBLOCK)
        return err_set(err, SPH_ERR_INPUT, "%s: seal: size below the user block", path);
    return SPH_OK;
}

/* Hash blocks first, first + stride, ... of path's body into h[i] (indexed by block). */
static sph_status hash_blocks(const char *path, uint64_t body, size_t first, size_t stride,
                              uint64_t *h, sph_error *err)
{
    const size_t n = block_count(body);
    if (first >= n)
        return SPH_OK;
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return err_set(err, SPH_ERR_INPUT, "cannot open %s: %s", path, strerror(errno));
    char *buf = malloc(IO_DIGEST_BLOCK);
    sph_status st = buf ? SPH_OK : err_set(err, SPH_ERR_RUNTIME, "out of memory hashing %s", path);
    for (size_t i = first; i < n && st == SPH_OK; i += stride) {
        const uint64_t off = (uint64_t)i * IO_DIGEST_BLOCK;
        const size_t want = body - off < IO_DIGEST_BLOCK ? (size_t)(body - off) : IO_DIGEST_BLOCK;
        size_t have = 0;
        while (have < want) {
            ssize_t r = pread(fd, buf + have, want - have, (off_t)(IO_USERBLOCK + off + have));
            if (r < 0 && errno == EINTR)
                continue;
            if (r <= 0) {
                st = err_set(err, SPH_ERR_INPUT, "cannot read %s: %s", path,
                             r < 0 ? strerror(errno) : "the file ended early");
                break;
            }
            have += (size_t)r;
        }
        if (st == SPH_OK)
            h[i] = hash64(buf, want);
    }
    free(buf);
    close(fd);
    return st;
}

/* The body digest of path, its blocks spread over the ranks (all) or hashed here alone. */
static sph_status body_digest(const char *path, uint64_t size, int all, uint64_t *digest,
                              sph_error *err)
{
    const uint64_t body = size - IO_USERBLOCK;
    const size_t n = block_count(body);
    const int P = all ? comm_size() : 1, me = all ? comm_rank() : 0;
    const size_t per = (n + (size_t)P - 1) / (size_t)P; /* blocks of each rank, at most */
    uint64_t *h = calloc(n ? n : 1, sizeof *h);
    uint64_t *mine = NULL, *every = NULL;
    sph_status st = h ? SPH_OK : err_set(err, SPH_ERR_RUNTIME, "out of memory hashing %s", path);
    if (st == SPH_OK)
        st = hash_blocks(path, body, (size_t)me, (size_t)P, h, err);
    if (st == SPH_OK && P > 1 && n > 0 &&
        (per > (size_t)INT32_MAX / (size_t)P || !(mine = calloc(per, sizeof *mine)) ||
         !(every = calloc(per * (size_t)P, sizeof *every))))
        st = err_set(err, SPH_ERR_RUNTIME, "out of memory hashing %s", path);
    if (all)
        st = comm_agree(st, err);
    if (st == SPH_OK && P > 1 && n > 0) {
        /* Rank r's blocks are r, r + P, ...: gathered in rank order, block r + j P lands at
         * every[r per + j]. The hashes travel as int64 bit patterns. */
        for (size_t j = 0; j < per && (size_t)me + j * (size_t)P < n; j++)
            mine[j] = h[(size_t)me + j * (size_t)P];
        comm_allgather_l((const int64_t *)mine, (int)per, (int64_t *)every);
        for (size_t i = 0; i < n; i++)
            h[i] = every[(i % (size_t)P) * per + i / (size_t)P];
    }
    if (st == SPH_OK) {
        XXH3_state_t c;
        XXH3_64bits_reset(&c);
        for (size_t i = 0; i < n; i++)
            combine_add(&c, h[i]);
        *digest = (uint64_t)XXH3_64bits_digest(&c);
    }
    free(every);
    free(mine);
    free(h);
    return st;
}

static sph_status check(const char *path, io_seal *s, int all, sph_error *err)
{
    int sealed = 0;
    sph_status st = io_seal_read(path, s, &sealed, err);
    if (st == SPH_OK && !sealed)
        st = err_set(err, SPH_ERR_INPUT,
                     "%s: no libsph seal in its first %d bytes (not a libsph >= 0.3 snapshot, "
                     "or its start is damaged)", path, IO_USERBLOCK);
    if (all)
        st = comm_agree(st, err);
    if (st != SPH_OK)
        return st;
    uint64_t d = 0;
    if ((st = body_digest(path, s->size, all, &d, err)) != SPH_OK)
        return st;
    if (d != s->digest)
        return err_set(err, SPH_ERR_INPUT,
                       "%s: the file's digest %016" PRIx64 " differs from its seal's %016" PRIx64
                       " (the file is damaged)", path, d, s->digest);
    return SPH_OK;
}

sph_status io_digest_check(const char *path, io_seal *s, sph_error *err)
{
    return check(path, s, 0, err);
}

sph_status io_digest_check_all(const char *path, io_seal *s, sph_error *err)
{
    return check(path, s, 1, err);
}

sph_status io_digest_seal_all(const char *tmp, io_seal *s, sph_error *err)
{
    struct stat sb;
    sph_status st = SPH_OK;
    if (stat(tmp, &sb) != 0)
        st = err_set(err, SPH_ERR_RUNTIME, "cannot stat %s: %s", tmp, strerror(errno));
    else if ((uint64_t)sb.st_size < IO_USERBLOCK)
        st = err_set(err, SPH_ERR_RUNTIME, "%s: shorter than its user block", tmp);
    if ((st = comm_agree(st, err)) != SPH_OK)
        return st;
    s->size = (uint64_t)sb.st_size;
    if ((st = body_digest(tmp, s->size, 1, &s->digest, err)) != SPH_OK)
        return st;
    if (comm_rank() == 0) {
        unsigned char ub[IO_USERBLOCK];
        io_seal_format(s, ub);
        int fd = open(tmp, O_WRONLY);
        ssize_t w = fd < 0 ? -1 : pwrite(fd, ub, IO_USERBLOCK, 0);
        const int e = errno;
        if (fd >= 0 && close(fd) != 0 && w == IO_USERBLOCK)
            w = -1;
        if (w != IO_USERBLOCK)
            st = err_set(err, SPH_ERR_RUNTIME, "cannot write the seal of %s: %s", tmp,
                         strerror(e));
    }
    return comm_agree(st, err);
}
