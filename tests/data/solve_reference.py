"""Reference values for tests/solve.rs: x(t) of m x'' + c x' + k x = 0 at 60 digits.

The coefficients are the exact rationals of the decimals as typed (the solver reads
14.14213562 as 1414213562/10^8), so the table tests the closed form against the equation the
student wrote, near critical damping and for a stiff system. Regenerate with
`python3 tests/data/solve_reference.py > tests/data/solve_reference.csv` (needs mpmath).
"""

from mpmath import mp, mpf, sqrt, exp, cosh, sinh, cos, sin, nstr

mp.dps = 60

# (m, c, k, x0, v0) as typed, and the times.
SYSTEMS = [
    ("5", "14.1421", "10", "2", "0", ["0.5", "1", "5", "20"]),
    ("5", "14.1421", "10", "2", "-3", ["0.5", "1", "5", "20"]),
    ("5", "14.14213562", "10", "2", "0", ["0.5", "1", "5", "20"]),
    ("5", "14.14213562", "10", "-1/2", "7", ["0.5", "1", "5", "20"]),
    ("5", "14.142135623730951", "10", "2", "0", ["0.5", "1", "5", "20"]),
    ("5", "14.1422", "10", "2", "0", ["0.5", "1", "5", "20"]),
    ("1", "10000", "1", "2", "0", ["0.0001", "1", "10000"]),
    ("1", "10000", "1", "1", "-1", ["0.0001", "1", "10000"]),
    ("1", "10000", "1", "0", "1", ["0.0001", "1", "10000"]),
]


def number(text):
    if "/" in text:
        p, q = text.split("/")
        return mpf(p) / mpf(q)
    return mpf(text)


def x_at(m, c, k, x0, v0, t):
    beta = c / (2 * m)
    d = beta**2 - k / m
    lift = v0 + beta * x0
    if d > 0:
        g = sqrt(d)
        inner = x0 * cosh(g * t) + lift * sinh(g * t) / g
    elif d < 0:
        w = sqrt(-d)
        inner = x0 * cos(w * t) + lift * sin(w * t) / w
    else:
        inner = x0 + lift * t
    return exp(-beta * t) * inner


print("m,c,k,x0,v0,t,x")
for m, c, k, x0, v0, times in SYSTEMS:
    for t in times:
        value = x_at(number(m), number(c), number(k), number(x0), number(v0), number(t))
        print(f"{m},{c},{k},{x0},{v0},{t},{nstr(value, 25, min_fixed=-1, max_fixed=-1)}")
