#!/usr/bin/python3
"""The surge-front measures of dam_break_front.py on particle sets whose front is known.

- A lattice block [0, L] x [0, H] (centres at (i + 1/2) s): the farthest floor particle and
  the one with neighbours are at L - s/2 (so the fronts, + s/2, are L); the fluid fraction on
  the floor (fluid mirrored in the floor and the back wall) is 1 inside, by the kernel's
  normalisation (the lattice sum of Wendland C2 at 1.3 spacings is 0.993), and 1/2 where
  the straight edge x = L meets the floor, by the kernel's
  symmetry: its front is L within the lattice sum's error (here below 0.02 s).
- The same block with one particle alone on the floor at 2L: the farthest-particle front
  jumps to 2L + s/2; the other two do not move (bit for bit).
- A wedge y < (L - x) tan(theta) on the lattice: the farthest-particle and fraction fronts
  lie behind the contact point L by less than s (1 + 1/(2 tan theta)) (the lattice's last
  floor particle), the one with neighbours behind the farthest particle (the thin tip has
  too few), and every offset halves when the spacing does (first order: the lattice scales
  with s).
- Volumes m/rho: a block whose volumes are all 1.2 s^2 reads a fraction 1.2 inside.
Exit status 0 when all hold."""
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dam_break_front import (floor_fraction, front_fraction, front_max,  # noqa: E402
                             front_neighbours)

FAILS = []


def check(ok, what):
    print("%s: %s" % ("ok" if ok else "FAIL", what))
    if not ok:
        FAILS.append(what)


def lattice(nx, ny, s):
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    return np.column_stack([(i.ravel() + 0.5) * s, (j.ravel() + 0.5) * s])


def main():
    L = 0.05715
    for n in (10, 20, 40):
        s = L / n
        R = 2.6 * s                          # the wcsph scene's support, 2 x 1.3 spacings
        x = lattice(n, 2 * n, s)
        fm, fn, ff = front_max(x, s), front_neighbours(x, s, R), front_fraction(x, s, R)
        check(abs(fm - L) < 1e-12 * L, "block a/%d: farthest particle front %.9g = L" % (n, fm))
        check(abs(fn - L) < 1e-12 * L, "block a/%d: front with neighbours %.9g = L" % (n, fn))
        check(abs(ff - L) < 0.02 * s,
              "block a/%d: fraction front (%.4f s from L)" % (n, (ff - L) / s))
        xg = np.array([0.0, 0.25 * L, 0.5 * L, 0.75 * L])
        phi = floor_fraction(x, np.full(len(x), s * s), R, xg)
        check(np.all(np.abs(phi - 1) < 1e-2), "block a/%d: fraction on the floor inside %s"
              % (n, np.array2string(phi, precision=4)))
        phi12 = floor_fraction(x, np.full(len(x), 1.2 * s * s), R, xg)
        check(np.allclose(phi12, 1.2 * phi, rtol=1e-12),
              "block a/%d: volumes 1.2 s^2 read 1.2x" % n)
        xd = np.vstack([x, [[2 * L, 0.5 * s]]])
        check(front_max(xd, s) == 2 * L + 0.5 * s,
              "block + drop a/%d: farthest particle at the drop" % n)
        check(front_neighbours(xd, s, R) == fn,
              "block + drop a/%d: front with neighbours unchanged" % n)
        check(front_fraction(xd, s, R) == ff, "block + drop a/%d: fraction front unchanged" % n)
    for th in (30.0, 15.0):
        tn = math.tan(math.radians(th))
        offs = []
        for n in (20, 40, 80):
            s = L / n
            R = 2.6 * s
            x = lattice(n + 3, int(n * tn) + 3, s)
            x = x[x[:, 1] < (L - x[:, 0]) * tn]
            o = [L - f for f in (front_max(x, s), front_neighbours(x, s, R),
                                 front_fraction(x, s, R))]
            bound = s * (1 + 1 / (2 * tn))
            check(0 <= o[0] < bound and 0 <= o[2] < bound and o[1] >= o[0],
                  "wedge %g deg a/%d: fronts behind L by %s s (bound %.3f s)"
                  % (th, n, ", ".join("%.3f" % (v / s) for v in o), bound / s))
            offs.append(o)
        ratios = np.array(offs[1:]) / np.array(offs[:-1])
        check(np.allclose(ratios, 0.5, atol=1e-9),
              "wedge %g deg: the offsets halve with the spacing" % th)
    if FAILS:
        print("%d check(s) failed" % len(FAILS))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
