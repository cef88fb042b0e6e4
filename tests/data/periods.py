#!/usr/bin/env python3
"""Generate tests/data/periods.csv, the reference table for the exact pendulum period.

The exact period of a pendulum of length l released from rest at angle alpha is

    T = 4 * sqrt(l / g) * K(k),   k = sin(alpha / 2),

with K the complete elliptic integral of the first kind (Sloughter, Section 8.5, Problem 2).
mpmath's `ellipk` takes the *parameter* m = k**2, as does the `ellip` crate.

The table is computed with mpmath at 50 significant digits. Every input is first rounded to
the IEEE-754 double the Rust test will parse (the amplitudes are written with `repr`, which
round-trips exactly), and mpmath then works on that exact binary value. So the reference is
the true period *of the f64 inputs*, and the Rust test measures only the error of
`exact_period`, not the rounding of pi/100 or 9.81 to binary.

This script is not run by the test suite; it documents how the committed CSV was made.
Regenerate with:

    pip install mpmath
    python3 tests/data/periods.py > tests/data/periods.csv
"""

import math
import sys

import mpmath

mpmath.mp.dps = 50

LENGTHS = ["0.5", "1", "2.5"]
GS = ["9.8", "9.81"]
# Each amplitude is computed in double precision exactly as the Rust code spells it
# (PI / 100.0, 179f64.to_radians() == 179 * (PI / 180), PI - 1e-3, ...).
AMPLITUDES = [
    1e-6,
    0.01,
    math.pi / 100,
    math.pi / 50,
    math.pi / 6,
    math.pi / 4,
    1.0,
    math.pi / 2,
    2.0,
    3.0,
    179.0 * (math.pi / 180.0),
    math.pi - 1e-3,
    math.pi - 1e-6,
]


def exact_period(length, g, amplitude):
    """The exact period at mpmath precision of the f64 values given."""
    l = mpmath.mpf(length)
    gg = mpmath.mpf(g)
    a = mpmath.mpf(amplitude)
    m = mpmath.sin(a / 2) ** 2
    return 4 * mpmath.sqrt(l / gg) * mpmath.ellipk(m)


def main(out):
    out.write("length,g,amplitude,exact\n")
    for length in LENGTHS:
        for g in GS:
            for amplitude in AMPLITUDES:
                t = exact_period(float(length), float(g), amplitude)
                out.write(
                    f"{length},{g},{amplitude!r},{mpmath.nstr(t, 30, min_fixed=-1, max_fixed=3)}\n"
                )


if __name__ == "__main__":
    main(sys.stdout)
