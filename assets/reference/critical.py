"""Reference table for the critical domain (Sec. V.C): eta_s(delta) (n1-n4), Delta eta_s(delta)
(n6) and the normalised shape P*_s(x) (eq. "new", n13), with gamma*'(0) = 3/10, n1*(0) = 1,
B(0) = 2 n1/(3 gamma') = 20/9, so that a = 2z = delta/(gamma' sqrt(B)) = sqrt(5) delta.

Two independent mpmath methods, each at high precision, must agree:
 1. parabolic cylinder functions (DLMF 12.5.1): M_nu(a) = Gamma(nu+1) e^{-a^2/4} D_{-nu-1}(-a),
    <u> = M_{3/2}/M_{1/2}, Var u = 3/2 + a<u> - <u>^2 (the identity behind n6), at dps = 70;
 2. the paper's Bessel forms (n2)-(n4) and (n6) taken literally, at dps = 110 (they cancel by
    up to ~30 digits at delta = 1e-8 and delta = -1e4, absorbed by the precision).
At delta = 0 method 2 is replaced by the limit sqrt(lambda1), sqrt(lambda2) (n7, n7.2).
P*_s(x) = <u>^{3/2} x^{1/2} exp(-(x<u> - a)^2/2) / M_{1/2}(a), with M_{1/2} from both methods,
and at delta = -inf / +inf the limits of (n13) (Maxwell-Boltzmann; the Dirac mass at x = 1,
stored pointwise as 0 and "inf"). For the finite deltas of the P* grid the script also checks
int P* dx = 1 and int x P* dx = 1 by mpmath quadrature.
Rows of kind "bessel" hold e^{-x} I_nu(x) and e^x K_nu(x) for nu = 1/4, 3/4 (dps 90, checked
against dps 60), on which the tests measure the complex-bessel crate.
The script prints the largest relative disagreement of the two methods (stored in the table's
description); every stored value is correct to its 30 written digits.

`python3 critical.py --coefficients` prints (does not write) the exact rational coefficients of
the asymptotic expansions used in model/src/critical/series.rs and their f64 values.
"""
import sys
from fractions import Fraction as Fr
from math import factorial

import mpmath as mp

import refcommon



def consts():
    """gamma*'(0) = 3/10, n1*(0) = 1, B(0) = 20/9 at the working precision."""
    gp = mp.mpf(3) / 10
    n1 = mp.mpf(1)
    return gp, n1, 2 * n1 / (3 * gp)


def by_pcfd(delta):
    """(<u>, Var u, M_{1/2}(a)) from parabolic cylinder functions."""
    with mp.workdps(70):
        GP, N1, B = consts()
        a = mp.mpf(delta) / (GP * mp.sqrt(B))
        d3 = mp.pcfd(-1.5, -a)
        d5 = mp.pcfd(-2.5, -a)
        m = mp.mpf(3) / 2 * d5 / d3
        var = mp.mpf(3) / 2 + a * m - m * m
        norm = mp.gamma(1.5) * mp.exp(-a * a / 4) * d3
        return +m, +var, +norm


def by_bessel(delta):
    """(<u>, Var u, M_{1/2}(a)) from the paper's forms (n2)-(n4), (n6) and the normalisation."""
    # The forms cancel by ~|z|^-2 digits as z -> 0 and ~|z|^3 as z -> -inf: 110 digits plus
    # twice the decades of 1/|z| absorb both.
    extra = max(0, int(-2 * mp.log10(abs(mp.mpf(delta))))) if delta != 0 else 0
    with mp.workdps(110 + extra):
        GP, N1, B = consts()
        d = mp.mpf(delta)
        z = d / (2 * GP * mp.sqrt(B))
        x = z * z
        if z > 0:
            I = lambda nu: mp.besseli(nu, x)
            psi2 = I(0.75) + I(-0.75) + I(0.25) + I(-0.25)
            psi1 = (3 + 6 * x) * psi2 + 2 * x * (I(1.75) + I(-1.75) + I(1.25) + I(-1.25))
            norm = mp.pi / mp.sqrt(2) * z ** 1.5 * mp.exp(-x) * psi2
        else:
            K = lambda nu: mp.besselk(nu, x)
            psi2 = K(0.25) - K(0.75)
            psi1 = (3 + 4 * x) * psi2 + 2 * x * (K(1.75) + K(-0.25) - K(1.25) - K(-0.75))
            norm = (-z) ** 1.5 * mp.exp(-x) * (-psi2)
        eta = mp.sqrt(B) * psi1 / (4 * z * psi2)
        width2 = (N1 + d * eta) / GP - eta * eta
        return +(eta / mp.sqrt(B)), +(width2 / B), +norm


def at_zero():
    m = mp.sqrt(2) * mp.gamma(1.25) / mp.gamma(0.75)
    return m, mp.mpf(3) / 2 - m * m, 2 ** (-mp.mpf(1) / 4) * mp.gamma(0.75)


def p_star(delta, x, m, norm):
    GP, _, B = consts()
    a = mp.mpf(delta) / (GP * mp.sqrt(B))
    x = mp.mpf(x)
    if x <= 0:
        return mp.mpf(0)
    return m ** 1.5 * mp.sqrt(x) * mp.exp(-(x * m - a) ** 2 / 2) / norm


def p_star_limit(delta, x):
    x = mp.mpf(x)
    if delta < 0:
        return 3 * mp.sqrt(3 * x / (2 * mp.pi)) * mp.exp(-3 * x / 2)
    return mp.inf if x == 1 else mp.mpf(0)


def rel(p, q):
    return abs(p - q) / abs(q) if q != 0 else abs(p - q)


def deltas():
    ordinary = [1e-300, 1e-8, 1e-3, 0.01, 0.05, 0.1, 0.2, 0.25, 0.3, 0.5, 0.6, 0.7, 0.8, 1.0,
                1.2, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.2, 4.4, 4.6, 5.0, 5.2, 5.5, 6.0, 7.0, 8.0,
                9.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 70.0, 100.0, 200.0, 300.0,
                500.0, 700.0, 1e3, 2e3, 3e3, 5e3, 7e3, 1e4]
    # The branch boundaries of model/src/critical: |a| = 1, a = -10, a = 12, with a = delta /
    # (0.3 sqrt(20/9)) in doubles, and neighbours 1e-12 away on either side.
    scale = 0.3 * (20.0 / 9.0) ** 0.5
    boundaries = [1.0 * scale, 10.0 * scale, 12.0 * scale]
    # A dense sweep, so that the worst error found is near the true worst: every 1/40 over
    # |delta| <= 10, where the methods of model/src/critical change and the error varies most.
    # Also the double next to -0.825 from below, where the width's error is near its largest.
    dense = [k / 40 for k in range(-400, 401)] + [-0.8250000000000002]
    out = [0.0] + dense
    for v in ordinary:
        out += [v, -v]
    for v in boundaries:
        for f in (1 - 1e-12, 1.0, 1 + 1e-12):
            out += [v * f, -v * f]
    return sorted(set(out))


BESSEL_XS = [1e-6, 1e-3, 0.01, 0.1, 0.25, 0.5, 1.0, 1.7, 2.5, 4.0, 7.0, 10.0, 17.0, 25.0, 36.0,
             70.0, 100.0, 1e3, 1e4]


def bessel_rows():
    """e^{-x} I_nu(x) and e^x K_nu(x), nu = 1/4, 3/4: the crate's accuracy is measured on these.
    Computed at dps 60 and checked against dps 90."""
    rows, worst = [], 0
    for nu in (0.25, 0.75):
        for x in BESSEL_XS:
            vals = []
            for dps in (60, 90):
                with mp.workdps(dps):
                    X = mp.mpf(x)
                    vals.append((mp.besseli(nu, X) * mp.exp(-X), mp.besselk(nu, X) * mp.exp(X)))
            worst = max(worst, rel(vals[0][0], vals[1][0]), rel(vals[0][1], vals[1][1]))
            rows.append({"kind": "bessel", "nu": nu, "x": x, "i_scaled": refcommon.s(vals[1][0]),
                         "k_scaled": refcommon.s(vals[1][1])})
    assert worst < mp.mpf(10) ** -50, worst
    return rows


XS = [1e-8, 1e-3, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.997, 0.999, 0.9999, 1.0, 1.0001,
      1.001, 1.003, 1.01, 1.1, 1.3, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0, 300.0]
P_DELTAS = [float("-inf"), -1e3, -1.0, 0.0, 2.0, 5.0, 1e3, float("inf")]


def coefficients(n_neg=36, n_pos=24):
    """Exact asymptotic coefficients (see model/src/critical/series.rs)."""
    N = max(n_neg, n_pos) + 2

    def poch(x, n):
        r = Fr(1)
        for i in range(n):
            r *= x + i
        return r

    def mul(p, q):
        return [sum(p[i] * q[k - i] for i in range(k + 1)) for k in range(N)]

    def div(p, q):
        out = []
        for k in range(N):
            out.append((p[k] - sum(out[i] * q[k - i] for i in range(k))) / q[0])
        return out

    def binom(nu, j):
        r = Fr(1)
        for i in range(j):
            r *= nu - i
        return r / factorial(j)

    def dfact(k):
        r = 1
        for i in range(1, 2 * k, 2):
            r *= i
        return r

    # normal phase, y = 1/b^2: e^{b^2/2} M_nu(-b) ~ Gamma(nu+1) b^{-nu-1} sum (-1/2)^k (nu+1)_{2k}/k! y^k
    p = [Fr(-1, 2) ** k * poch(Fr(3, 2), 2 * k) / factorial(k) for k in range(N)]
    q = [Fr(-1, 2) ** k * poch(Fr(5, 2), 2 * k) / factorial(k) for k in range(N)]
    rho = div(q, p)  # b <u> = (3/2) rho
    rho2 = mul(rho, rho)
    v = [Fr(3, 2) * ((1 if k == 0 else 0) - rho[k]) - (Fr(9, 4) * rho2[k - 1] if k else 0)
         for k in range(N)]
    assert v[0] == 0
    var_neg = v[1:]  # b^2 Var u
    # ordered phase, y = 1/a^2: M_nu(a) ~ sqrt(2 pi) a^nu sum C(nu, 2k) (2k-1)!! y^k
    P = [binom(Fr(1, 2), 2 * k) * dfact(k) for k in range(N)]
    Q = [binom(Fr(3, 2), 2 * k) * dfact(k) for k in range(N)]
    sig = div([Q[k + 1] - P[k + 1] for k in range(N - 1)] + [Fr(0)], P)[: N - 1]  # a s
    sig2 = mul(sig + [Fr(0)], sig + [Fr(0)])
    var_pos = [(Fr(3, 2) if k == 0 else 0) - sig[k] - (sig2[k - 1] if k else 0)
               for k in range(N - 1)]
    return {
        "MEAN_NEG": rho[:n_neg], "VAR_NEG": var_neg[:n_neg], "NORM_NEG": p[:n_neg],
        "EXCESS_POS": sig[:n_pos], "VAR_POS": var_pos[:n_pos], "NORM_POS": P[:n_pos],
    }


def main():
    if "--coefficients" in sys.argv:
        for name, c in coefficients().items():
            print(name, "exact:", ", ".join(str(x) for x in c[:6]), "...")
            print(name, "f64:", ", ".join(repr(float(x)) for x in c))
        return
    mp.mp.dps = 60
    GP, _, B = consts()
    cases = []
    worst = {"eta_s": 0, "width": 0, "norm": 0}
    shapes = {}
    for d in deltas():
        if d == 0.0:
            m1, v1, n1 = by_pcfd(d)
            m2, v2, n2 = at_zero()
        else:
            m1, v1, n1 = by_pcfd(d)
            m2, v2, n2 = by_bessel(d)
        worst["eta_s"] = max(worst["eta_s"], rel(m1, m2))
        worst["width"] = max(worst["width"], rel(mp.sqrt(v1), mp.sqrt(v2)))
        worst["norm"] = max(worst["norm"], rel(n1, n2))
        shapes[d] = (m2, n2)
        cases.append({"kind": "moments", "delta": d, "eta_s": refcommon.s(mp.sqrt(B) * m2),
                      "width": refcommon.s(mp.sqrt(B * v2))})
    cases.append({"kind": "moments", "delta": "inf", "eta_s": "inf",
                  "width": refcommon.s(mp.sqrt(B))})
    cases.append({"kind": "moments", "delta": "-inf", "eta_s": "0", "width": "0"})
    worst_p = 0
    worst_quad = 0
    for d in P_DELTAS:
        if abs(d) != float("inf"):
            m, norm = shapes[d] if d in shapes else by_bessel(d)[::2]
            m1, _, n1 = by_pcfd(d)
            a = mp.mpf(d) / (GP * mp.sqrt(B))
            f = lambda x: p_star(d, x, m, norm)
            w = 1 / a if a > 1 else 1
            pts = [0, max(0, 1 - 40 * w), 1, 1 + 40 * w, mp.inf] if a > 1 else [0, 1, 5, mp.inf]
            worst_quad = max(worst_quad, abs(mp.quad(f, pts) - 1),
                             abs(mp.quad(lambda x: x * f(x), pts) - 1))
        for x in XS:
            if abs(d) == float("inf"):
                p = p_star_limit(d, x)
            else:
                p = p_star(d, x, m, norm)
                if p > mp.mpf(10) ** -300:
                    worst_p = max(worst_p, rel(p_star(d, x, m1, n1), p))
            cases.append({"kind": "pstar", "delta": refcommon.s(d) if abs(d) == float("inf")
                          else d, "x": x, "p": refcommon.s(p)})
    cases += bessel_rows()
    print("max rel disagreement pcfd vs Bessel:", {k: mp.nstr(v, 3) for k, v in worst.items()},
          "P*:", mp.nstr(worst_p, 3), "quadrature |int P* - 1|, |<x> - 1|:", mp.nstr(worst_quad, 3))
    assert max(worst.values()) < mp.mpf(10) ** -40 and worst_p < mp.mpf(10) ** -40
    assert worst_quad < mp.mpf(10) ** -30
    desc = ("Critical domain (Sec. V.C): eta_s and width Delta eta_s (n1-n4, n6) at exact double "
            "deltas incl. the branch boundaries of model/src/critical, and P*_s(x) (eq. new, n13). "
            "Two mpmath methods (parabolic cylinder functions at dps 70; the paper's Bessel forms "
            "at dps 110) agree to " + mp.nstr(max(max(worst.values()), worst_p), 2) +
            " relative; P* is normalised with <x> = 1 to " + mp.nstr(worst_quad, 2) +
            " (mpmath quad). Values correct to the 30 written digits. delta = +inf: P* is the "
            "Dirac mass at x = 1, stored pointwise. kind = bessel: e^-x I_nu(x), e^x K_nu(x), "
            "nu = 1/4, 3/4 (dps 90, checked at dps 60), to measure the Bessel crate.")
    refcommon.write_table("critical", desc, cases, 60)


if __name__ == "__main__":
    main()
