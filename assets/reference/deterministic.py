"""Reference table for the deterministic limit phi_0s(xi*) (3.10, Fig. 9).

phi_0s = 0 for xi* <= 1, else the root of gamma*(phi) = xi* with gamma* from (b6a). Inputs
are exact doubles xi* (from 1 + 2^-52 and 1 + 1e-12 through 1 + 1e-6, 1.001, 1.5, 2, 10, 1e3,
1e6 up to 1e150, and a few <= 1): 59 in all.

Method 1 (stored): gamma* = M(-1/2, 5/2, -3 phi/2) (mpmath hyp1f1; the identity with (b6a)
is checked in kinetic.py), gamma* - 1 - (xi* - 1) solved by mpmath's bracketing Anderson-Bjorck
solver at 60 digits plus the digits lost in gamma* - 1 (= -log10(xi* - 1)), on the bracket
[lo, hi] with lo = (xi* - 1)/(3/10) (gamma* - 1 <= 3 phi/10 by concavity) and hi = 2 lo, both
raised until gamma* - 1 > xi* - 1 at hi.
Method 2 (check): eight Newton steps on the closed form (b6a) itself at 40 more digits (and
three times the cancellation digits), started from method 1; both must agree to 1e-45 relative, so the 30 stored digits are correct.
"""
import math

import mpmath
from mpmath import mp, mpf

import refcommon

DPS = 60


def extra_digits(xi):
    return max(0, int(math.ceil(-math.log10(xi - 1)))) + 5 if xi > 1 else 0


def gamma_kummer(phi):
    return mpmath.hyp1f1(mpf(-1) / 2, mpf(5) / 2, -mpf(3) / 2 * phi)


def gamma_closed(p):
    x = mpmath.sqrt(3 * p / 2)
    return (1 + 3 * p) * mpmath.exp(-3 * p / 2) / (8 * p) - mpmath.sqrt(2 * mpmath.pi / 3) * (
        1 - 6 * p - 9 * p**2
    ) * mpmath.erf(x) / (16 * p ** mpf(1.5))


def root_kummer(xi):
    with mp.workdps(DPS + extra_digits(xi)):
        d = mpf(xi) - 1
        f = lambda p: (gamma_kummer(p) - 1) - d
        lo = d / mpf("0.3")  # gamma* - 1 <= (3/10) phi (concavity): f(lo) <= 0
        hi = 2 * lo
        while f(hi) <= 0:
            lo, hi = hi, 4 * hi
        return +mpmath.findroot(f, (lo, hi), solver="anderson")


def root_closed(xi, start):
    with mp.workdps(DPS + 40 + 3 * extra_digits(xi)):
        d = mpf(xi) - 1
        p = mpf(start)
        for _ in range(8):  # quadratic convergence from a 60-digit start
            slope = mpf(3) / 10 * mpmath.hyp1f1(mpf(1) / 2, mpf(7) / 2, -mpf(3) / 2 * p)
            p -= ((gamma_closed(p) - 1) - d) / slope
        return +p


def inputs():
    xis = [-1.0, 0.0, 0.5, 0.999999, 1.0, 1 + 2.0**-52, 1 + 1e-15, 1 + 1e-12, 1 + 1e-10, 1 + 1e-9]
    xis += [1 + 1e-8, 1 + 1e-7, 1 + 1e-6, 1 + 1e-5, 1 + 1e-4, 1.0003, 1.001, 1.003, 1.01, 1.02]
    xis += [1.05, 1.1, 1.15, 1.2, 1.25, 1.3, 1.4, 1.5, 1.6, 1.75, 1.9, 2.0, 2.25, 2.5, 3.0, 3.5]
    xis += [4.0, 5.0, 6.0, 7.5, 10.0, 15.0, 20.0, 30.0, 50.0, 75.0, 100.0, 300.0, 1e3, 3e3, 1e4]
    xis += [1e5, 1e6, 1e8, 1e10, 1e20, 1e50, 1e100, 1e150]
    return xis


def main():
    mp.dps = DPS  # refcommon.s converts at the global precision
    cases = []
    for xi in inputs():
        if xi <= 1:
            cases.append({"xi": xi, "phi_0s": refcommon.s(0)})
            continue
        r1 = root_kummer(xi)
        r2 = root_closed(xi, r1)
        assert abs(r1 - r2) < 1e-45 * r1, (xi, r1, r2)
        cases.append({"xi": xi, "phi_0s": refcommon.s(r1)})
    refcommon.write_table(
        "deterministic",
        "phi_0s(xi*) (3.10): the root of gamma*(phi) = xi* (b6a) for xi* > 1, else 0; "
        "Kummer form at >= 60 digits beyond the cancellation in gamma* - 1, checked by Newton "
        "on the closed form to 1e-45",
        cases,
        DPS,
    )


if __name__ == "__main__":
    main()
