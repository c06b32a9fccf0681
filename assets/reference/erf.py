"""Reference table for erf and erfc (DLMF 7.2.1, 7.2.2) at exact doubles x.

Points: 0, subnormal and tiny x, both sides (a few ulps) of every branch point of
model/src/erf.rs (2^-56, 2^-28, 1/4, 0.84375, 1.25, 1/0.35, 6, 28), the region where erfc
becomes subnormal and underflows (26 ... 28), large x, a uniform grid on [0, 6], a seeded
log-uniform sample on [1e-3, 30], and the negatives of most of them: 656 in all.

Values: mpmath erf and erfc at 50 digits (erfc directly, also for x < 0); for x > 1e10, where
mpmath's erfc fails, the asymptotic series DLMF 7.12.1 to two terms (error < 1e-40 relative). Check: every value is recomputed at 80 digits and must agree
to 1e-45 relative, so the 30 stored digits are correct.
"""
import math
import random

import mpmath
from mpmath import mp, mpf

import refcommon
from refcommon import around

DPS = 50



def inputs():
    xs = [0.0, 5e-324, 1e-323, 1e-320, 1e-310, 2.2250738585072014e-308, 1e-305, 1e-300, 1e-200]
    xs += [1e-100, 1e-50, 1e-30, 1e-20, 1e-17, 1e-15, 1e-12, 1e-10, 1e-8, 1e-6, 1e-5, 1e-4]
    xs += [1e-3, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6174, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2]
    for xb in [2.0**-56, 2.0**-28, 0.25, 0.84375, 1.25, 1 / 0.35, 6.0, 28.0, 1e-300]:
        xs += around(xb, 3)
    xs += [1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 5.9, 7.0, 8.0, 10.0, 15.0, 20.0, 25.0]
    xs += [26.0, 26.5, 26.55, 26.6, 27.0, 27.2, 27.25, 27.3, 27.5, 30.0, 50.0, 100.0, 1e10]
    xs += [1e100, 1e300, 1.7976931348623157e308]
    xs += [i / 16 for i in range(1, 97)]
    rng = random.Random(20261212)
    xs += [10 ** rng.uniform(-3, math.log10(30)) for _ in range(120)]
    xs = sorted(set(xs))
    return xs + [-x for x in xs if x != 0.0 and x < 30]


def values(x, dps):
    with mp.workdps(dps):
        x = mpf(x)
        if x > 1e10:
            # mpmath's erfc overflows a float for x ~ 1e300; DLMF 7.12.1 to two terms is
            # exact to 1e-40 relative here (the next term is 3/(4 x^4)).
            return mpf(1), mpmath.exp(-x * x) / (x * mpmath.sqrt(mpmath.pi)) * (1 - 1 / (2 * x * x))
        return mpmath.erf(x), mpmath.erfc(x)


def main():
    mp.dps = DPS  # refcommon.s converts at the global precision
    cases = []
    for x in inputs():
        e, c = values(x, DPS)
        e2, c2 = values(x, 80)
        for a, b in [(e, e2), (c, c2)]:
            assert a == b or abs(a - b) < 1e-45 * abs(b), (x, a, b)
        cases.append({"x": x, "erf": refcommon.s(e), "erfc": refcommon.s(c)})
    refcommon.write_table(
        "erf",
        "erf(x) and erfc(x) at exact double x (mpmath at 50 digits, checked at 80)",
        cases,
        DPS,
    )


if __name__ == "__main__":
    main()
