"""Reference table for the friction and noise of the maximum-entropy fluid (App. B).

For 244 doubles phi (0, subnormals, tiny, dense around every branch switch of
model/src/kinetic.rs and model/src/erf.rs, large, up to f64::MAX, and a seeded log-uniform
sample of 100 on [1e-6, 1e3]) it stores
gamma* (b6a), gamma*' (the phi-derivative of b6a), gamma* - 1, n1* (b6b), n2* (b6c) and
B (3.15) = ((2/3) n1* + (4/5) phi n2*) / gamma*'.

Method 1 (stored): the paper's closed forms (b6a-b6c), evaluated in mpmath at a working
precision of 70 digits plus the digits the closed forms lose to cancellation as phi -> 0
(their terms are ~phi^(-5/2), and gamma* - 1 ~ phi loses one more power), so that at least
60 correct digits survive; gamma*' is sympy's symbolic derivative of (b6a) at the same
precision. At phi = 0 (where the closed forms are 0/0) the exact limits are stored:
gamma* = 1, gamma*' = 3/10, n1* = n2* = 1, B = 20/9, gamma* - 1 = 0.

Checks (the script stops on failure): method 1 is recomputed at 25 more digits, and compared
with method 2, the Kummer forms gamma* = M(-1/2, 5/2, -u), gamma*' = (3/10) M(1/2, 7/2, -u),
n1* = M(-3/2, 3/2, -u), n2* = M(-1/2, 7/2, -u), u = 3 phi / 2 (mpmath hyp1f1, an independent
algorithm); all agree to 1e-45 relative, so the 30 stored digits are all correct.
Values beyond f64::MAX (n1* for phi > ~3.6e205, B for phi > ~8e153) are stored as such; a
double parse gives +inf, which is the correct double result.
"""
import math
import random

import mpmath
import sympy
from mpmath import mp, mpf

import refcommon
from refcommon import around

P = sympy.symbols("phi", positive=True)
SQ = sympy.sqrt
ERF = sympy.erf(SQ(3 * P / 2))
EXPO = sympy.exp(-3 * P / 2)
G_EXPR = (1 + 3 * P) * EXPO / (8 * P) - SQ(2 * sympy.pi / 3) * (1 - 6 * P - 9 * P**2) * ERF / (
    16 * P ** sympy.Rational(3, 2)
)
GP_EXPR = sympy.diff(G_EXPR, P)
N1_EXPR = (5 + 3 * P) * EXPO / 8 + SQ(2 * sympy.pi / (3 * P)) * (3 + 18 * P + 9 * P**2) * ERF / 16
N2_EXPR = sympy.Rational(5, 48) * (-1 + 2 * P + 3 * P**2) * EXPO / P**2 + sympy.Rational(
    5, 96
) * SQ(2 * sympy.pi / 3) * (1 - 3 * P + 9 * P**2 + 9 * P**3) * ERF / P ** sympy.Rational(5, 2)
FUNCS = {
    name: sympy.lambdify(P, e, modules="mpmath")
    for name, e in [("gamma", G_EXPR), ("gamma_prime", GP_EXPR), ("n1", N1_EXPR), ("n2", N2_EXPR)]
}


def lost_digits(phi):
    """Digits the closed forms lose to cancellation at phi (plus one power for gamma* - 1)."""
    if phi >= 1:
        return 0
    return int(math.ceil(-3.5 * math.log10(phi))) + 5


def closed(phi, extra):
    with mp.workdps(70 + lost_digits(phi) + extra):
        x = mpf(phi)
        v = {k: f(x) for k, f in FUNCS.items()}
        v["gamma_minus_one"] = v["gamma"] - 1
        v["b"] = (mpf(2) / 3 * v["n1"] + mpf(4) / 5 * x * v["n2"]) / v["gamma_prime"]
        return {k: +val for k, val in v.items()}


def kummer(phi):
    with mp.workdps(70 + lost_digits(phi)):
        u = mpf(3) / 2 * mpf(phi)
        g = mpmath.hyp1f1(-0.5, 2.5, -u)
        v = {
            "gamma": g,
            "gamma_minus_one": g - 1,
            "gamma_prime": mpf(3) / 10 * mpmath.hyp1f1(0.5, 3.5, -u),
            "n1": mpmath.hyp1f1(-1.5, 1.5, -u),
            "n2": mpmath.hyp1f1(-0.5, 3.5, -u),
        }
        v["b"] = (mpf(2) / 3 * v["n1"] + mpf(4) / 5 * mpf(phi) * v["n2"]) / v["gamma_prime"]
        return v



def inputs():
    phis = [0.0, 5e-324, 1e-323, 1e-310, 2.2250738585072014e-308, 1e-300, 1e-200, 1e-100, 1e-50]
    phis += [10.0**k for k in range(-30, 0, 2)]
    phis += [3e-6, 3.3333333333333333e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 0.01, 0.03, 0.05]
    phis += [0.1, 0.138, 0.2, 0.25, 1 / 3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.5]
    phis += [i / 8 for i in range(13, 41)]  # 1.625 ... 5, the series / closed-form crossover
    phis += around(2.0) + around(1.0) + around(3.0) + around(4.0)
    # erf's branch points x = 0.84375, 1.25, 1/0.35, 6 at x = sqrt(3 phi / 2)
    for xb in [0.84375, 1.25, 1 / 0.35, 6.0]:
        phis += around(xb * xb / 1.5, 1)
    # e^(-3 phi / 2) underflows at 3 phi / 2 = 745.2
    phis += around(745.2 / 1.5, 1)
    phis += [6.0, 7.0, 8.0, 10.0, 12.5, 15.0, 20.0, 30.0, 50.0, 100.0, 200.0, 300.0, 400.0]
    phis += [600.0, 1e3, 3e3, 1e4, 1e5, 1e6, 1e8, 1e10, 1e12, 1e15, 1e20, 1e30, 1e50, 1e100]
    phis += [1e150, 8e153, 1e154, 1e200, 3e205, 4e205, 1e250, 1e300, 1e307, 1.7976931348623157e308]
    rng = random.Random(20261212)
    phis += [10 ** rng.uniform(-6, 3) for _ in range(100)]  # a seeded log-uniform sample
    return sorted(set(phis))


def check(a, b, what, phi, tol):
    for k in a:
        if a[k] == b[k]:
            continue
        rel = abs(a[k] - b[k]) / abs(b[k])
        assert rel < tol, (what, k, phi, mpmath.nstr(rel, 5))


def main():
    mp.dps = 70  # refcommon.s converts at the global precision
    cases = []
    for phi in inputs():
        if phi == 0.0:
            exact = {"gamma": 1, "gamma_minus_one": 0, "gamma_prime": mpf(3) / 10, "n1": 1, "n2": 1,
                     "b": mpf(20) / 9}
            cases.append({"phi": phi, **{k: refcommon.s(v) for k, v in exact.items()}})
            continue
        v = closed(phi, 0)
        check(v, closed(phi, 25), "precision", phi, 1e-50)
        check(v, kummer(phi), "kummer", phi, 1e-45)
        cases.append({"phi": phi, **{k: refcommon.s(val) for k, val in v.items()}})
    refcommon.write_table(
        "kinetic",
        "gamma*, gamma*', gamma*-1, n1*, n2* (b6a-b6c) and B (3.15) of the maximum-entropy fluid "
        "at exact double phi; closed forms at >= 70 digits beyond cancellation, checked against "
        "the Kummer forms and a 25-digit-higher recomputation to 1e-45",
        cases,
        70,
    )


if __name__ == "__main__":
    main()
