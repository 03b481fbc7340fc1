#!/usr/bin/python3
"""Crafted snapshots for tests/test_verify.cpp: copy SRC to DST and break one thing.

    craft.py SRC DST CASE

CASE is one of
- the names in CASES below: an attribute or a dataset value made out of range, the datasets'
  checksums kept valid (h5py recomputes Fletcher32 on write) and the file resealed (a file as
  a faulty writer would make it: the range checks behind the seal must catch it);
- flip:NAME: one bit flipped in the middle of the first chunk of /particles/NAME on disk,
  the seal left alone (the whole-file digest no longer matches);
- flip_resealed:NAME: the same flip, then the file resealed (Fletcher32 must catch it);
- byte:FRACTION: the byte at FRACTION (0..1) of the file's length inverted, seal left alone;
- truncate: the last 100 bytes cut off;
- reseal: nothing changed, the seal recomputed (it must equal the one libsph wrote).
Resealing is this script's own implementation of the seal (lib/src/io/digest.h: XXH3-64 of
4 MiB blocks after the 512-byte user block, the block hashes hashed again), with Debian's
python3-xxhash. Prints nothing; exits 1 on a bad CASE."""
import shutil
import struct
import sys

import h5py
import numpy as np
import xxhash

USERBLOCK = 512
BLOCK = 4 << 20


def reseal(path):
    """The seal of path as a faulty writer would make it: the file's own step, time and
    particle_count where the seal can hold them (else the old seal's), its digest."""
    with h5py.File(path, "r") as f:
        attrs = {k: f.attrs[k] for k in ("step", "time", "particle_count") if k in f.attrs}
    with open(path, "rb") as fh:
        data = fh.read()
    head = data[:USERBLOCK].rstrip(b"\0").decode().splitlines()
    fields = dict(line.split(" ", 1) for line in head[1:])
    for key in ("step", "particle_count"):
        if key in attrs and int(attrs[key]) >= 0:
            fields[key] = "%d" % int(attrs[key])
    if "time" in attrs and np.isfinite(attrs["time"]) and float(attrs["time"]) >= 0:
        fields["time"] = "%.17g" % float(attrs["time"])
    body = data[USERBLOCK:]
    hashes = b"".join(struct.pack("<Q", xxhash.xxh3_64_intdigest(body[i:i + BLOCK]))
                      for i in range(0, len(body), BLOCK))
    digest = xxhash.xxh3_64_intdigest(hashes)
    text = "%s\nsize %d\ndigest xxh3-64/%d %016x\n" % (head[0], len(data), BLOCK, digest)
    for key in ("step", "time", "particle_count", "checkpoint"):
        text += "%s %s\n" % (key, fields[key])
    text += "header %016x\n" % xxhash.xxh3_64_intdigest(text.encode())
    with open(path, "r+b") as fh:
        fh.write(text.encode().ljust(USERBLOCK, b"\0"))


def set_attr(name, value):
    def apply(f):
        f.attrs[name] = value
    return apply


def set_rows(name, fn):
    def apply(f):
        d = f["particles"][name]
        v = d[...]
        fn(v)
        d[...] = v
    return apply


def all_ids_zero(v):
    v[:] = 0


def id_at_next_id(f):
    d = f["particles/id"]
    v = d[...]
    v[5] = int(f.attrs["next_id"])
    d[...] = v


def id_duplicate_far(f):
    d = f["particles/id"]
    v = d[...]
    v[-1] = v[0]  # the first and the last row: different ranks' shares on a restart
    d[...] = v


def another_scene_text(f):
    f.attrs["scene_text"] = str(f.attrs["scene_text"]).replace("xsph_eps: 0.4", "xsph_eps: 0.3")


CASES = {
    "mass_negative": set_rows("mass", lambda v: v.__setitem__(17, -1.0)),
    "mass_last_negative": set_rows("mass", lambda v: v.__setitem__(-1, -1.0)),
    "mass_nan": set_rows("mass", lambda v: v.__setitem__(3, np.nan)),
    "position_nan": set_rows("position", lambda v: v.__setitem__((3, 1), np.nan)),
    "velocity_inf": set_rows("velocity", lambda v: v.__setitem__((4, 0), np.inf)),
    "ids_all_zero": set_rows("id", all_ids_zero),
    "id_negative": set_rows("id", lambda v: v.__setitem__(2, -3)),
    "id_at_next_id": id_at_next_id,
    "id_duplicate_far": id_duplicate_far,
    "particle_count_negative": set_attr("particle_count", np.int64(-1)),
    "particle_count_wrong": set_attr("particle_count", np.int64(5)),
    "time_nan": set_attr("time", np.float64("nan")),
    "time_negative": set_attr("time", np.float64(-1.0)),
    "step_negative": set_attr("step", np.int64(-5)),
    "dt_zero": set_attr("dt", np.float64(0.0)),
    "dt_inf": set_attr("dt", np.float64("inf")),
    "energy_quantum_zero": set_attr("energy_quantum", np.float64(0.0)),
    "energy_quantum_nan": set_attr("energy_quantum", np.float64("nan")),
    "next_id_zero": set_attr("next_id", np.int64(0)),
    "version_major": set_attr("version", "99.0.0"),
    "version_minor": set_attr("version", "0.99.0"),
    "version_garbage": set_attr("version", "banana"),
    "dimension_four": set_attr("dimension", np.int64(4)),
    "scene_text_swapped": another_scene_text,
}


def flip(path, name):
    with h5py.File(path, "r") as f:
        info = f["particles"][name].id.get_chunk_info(0)
    with open(path, "r+b") as fh:
        off = info.byte_offset + info.size // 2
        fh.seek(off)
        b = fh.read(1)
        fh.seek(off)
        fh.write(bytes([b[0] ^ 0x10]))


def main():
    src, dst, case = sys.argv[1:4]
    shutil.copy(src, dst)
    if case.startswith("flip:"):
        flip(dst, case[5:])
    elif case.startswith("flip_resealed:"):
        flip(dst, case[14:])
        reseal(dst)
    elif case.startswith("byte:"):
        with open(dst, "r+b") as fh:
            size = fh.seek(0, 2)
            off = min(size - 1, int(float(case[5:]) * size))
            fh.seek(off)
            b = fh.read(1)
            fh.seek(off)
            fh.write(bytes([b[0] ^ 0xFF]))
    elif case == "reseal":
        reseal(dst)
    elif case == "truncate":
        with open(dst, "r+b") as fh:
            fh.truncate(fh.seek(0, 2) - 100)
    elif case in CASES:
        with h5py.File(dst, "r+") as f:
            CASES[case](f)
        reseal(dst)
    else:
        print("unknown case " + case, file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
