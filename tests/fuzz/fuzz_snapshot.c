/* libFuzzer target: the bytes are written to a temporary file which is then held to the
 * restart checks (io_snapshot_verify) and read as a 2D restart would read it
 * (io_read_snapshot into a registry of the fields every run restores). Garbage must give
 * SPH_ERR_INPUT, never a crash, a leak or a hang. Built with -DSPH_BUILD_FUZZ=ON
 * (tests/fuzz/run_fuzz.sh).
 *
 * Built twice. fuzz_snapshot takes the bytes as the whole file: a damaged file as a restart
 * meets it, refused by its seal before HDF5 sees it. fuzz_snapshot_sealed
 * (FUZZ_SEALED) takes them as the file after its user block and seals them with a valid
 * digest first: a forged file, which reaches HDF5's parser and the range checks behind it. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/digest.h"
#include "io/snapshot.h"
#include "particles/fields.h"

static char path[64];

static int write_input(const uint8_t *data, size_t size)
{
    if (!path[0]) {
        /* In the working directory (run_fuzz.sh's, which removes what a crashed process
         * leaves) */
        snprintf(path, sizeof path, "sph_fuzz_snapshot_%ld.h5", (long)getpid());
    }
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return -1;
    int ok = 1;
#ifdef FUZZ_SEALED
    io_seal seal = {IO_USERBLOCK + (uint64_t)size, io_digest_memory(data, size), 0, 0.0, 0, 0};
    unsigned char ub[IO_USERBLOCK];
    io_seal_format(&seal, ub);
    ok = fwrite(ub, 1, sizeof ub, fp) == sizeof ub;
#endif
    ok = ok && fwrite(data, 1, size, fp) == size;
    return fclose(fp) == 0 && ok ? 0 : -1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (write_input(data, size) != 0)
        return 0;
    sph_error err;
    memset(&err, 0, sizeof err);
    (void)io_snapshot_verify(path, &err);

    fields_registry r;
    fields_init(&r);
    const unsigned rw = FIELD_OUTPUT | FIELD_RESTART;
    if (fields_add(&r, "position", "m", FIELD_F64, 2, rw | FIELD_SORT) >= 0 &&
        fields_add(&r, "velocity", "m/s", FIELD_F64, 2, rw | FIELD_SORT) >= 0 &&
        fields_add(&r, "mass", "kg", FIELD_F64, 1, rw | FIELD_SORT) >= 0 &&
        fields_add(&r, "density", "kg/m^3", FIELD_F64, 1, rw | FIELD_SORT) >= 0 &&
        fields_add(&r, "id", "1", FIELD_I64, 1, rw | FIELD_SORT) >= 0) {
        io_meta m;
        char *strings = NULL;
        memset(&m, 0, sizeof m);
        memset(&err, 0, sizeof err);
        (void)io_read_snapshot(path, &r, &m, &strings, &err);
        free(strings);
    }
    fields_free(&r);
    unlink(path);
    return 0;
}
