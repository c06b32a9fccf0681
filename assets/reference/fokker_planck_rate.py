"""Reference table fokker_planck_rate.json: the relaxation rate lambda1 of the Fokker-Planck equation (3.4).

(3.4) is dP/ds = d/dphi [A P + d/dphi (D P)] with A = phi (gamma* - xi*) - h n1*,
D = h [(2/3) phi n1* + (4/5) phi^2 n2*] and zero flux at phi = 0 and oo (fokker_planck.py and the
module docs of model/src/fokker_planck/mod.rs).  With the stationary state D P_s = e^-U, U' = A/D,
and P = P_s q, the flux is -D P_s q', so dP/ds = L P becomes P_s dq/ds = (D P_s q')': -L is
self-adjoint in L^2(1/P_s), and in x = ln(phi) the eigenproblem is the Sturm-Liouville problem
    -(p q_x)_x = lambda w q,   p = e^(-U - x),   w = e^(-U) / kappa,   kappa = D/phi,
with natural (zero-flux) conditions at both ends.  lambda1, the smallest nonzero eigenvalue, is the
minimum of the Rayleigh quotient  int p q_x^2 dx / int w q^2 dx  over q orthogonal (weight w) to 1.

Method: Rayleigh-Ritz with continuous piecewise polynomials of degree n in x (hp finite elements,
the hierarchical basis of hats and integrated Legendre polynomials (P_j - P_(j-2))/sqrt(2(2j-1))).
The panels are those of fokker_planck.py's march (width w/4 at the minimum of U, w the peak's width
in x, growing by 1.15 per panel), here also capped so that U varies by at most 3 across a panel and
at 3 (then 2, see SETTINGS) in x; the march stops once both weights w and p phi^2 (the integrand p q_x^2 on the left,
where q_x ~ phi) have fallen below e^-tail of their value at the peak.  U at the nodes comes from
fokker_planck.py's Gauss collocation integration of dU/dx (its Stationary.du, gamma*, n1*, n2* and
Gauss-Legendre rule are imported, not copied), and m-point Gauss-Legendre on each panel gives the
stiffness and mass matrices K, M (banded, half-bandwidth n).  lambda1 is found by inverse iteration
on K - sigma M (sigma < 0, the constant mode projected out) followed by Rayleigh quotient iteration,
banded LDL^T solves; Sylvester's inertia of K - sigma M at sigma = lambda1 (1 -+ 1e-8) (one and two
negative pivots: the eigenvalues 0 and lambda1 below) proves it is the smallest nonzero one.

Self-checks (the script stops unless all pass):
- the exactly solvable Laguerre case (the normal-phase limit (b25): A = c phi - h n, D = (2/3) h n phi,
  spectrum k c exactly) gives lambda1 = c to < 1e-30 relative at both settings below;
- every case is computed twice, independently: at dps 50 with degree 14, 36 Gauss nodes per panel,
  tails cut at e^-90, and at dps 70 with degree 20, 48 nodes, panels 2/3 as wide and tails cut at
  e^-115; both must agree to 1e-30 relative.
Measured (run of 2026-12-13): the Laguerre case 1.6e-39 and 3.2e-50; the two settings agree to
<= 2.8e-34 (at (2, 0.1); <= 1.6e-37 in every other case), so every stored 30-digit value is
correct to all its digits.  Run time: 627 s (under nice, one core of the shared 2-vCPU Xeon VM
with other jobs running; ~1 min per case, most of it the dps-70 setting's ~1900 unknowns).
"""
import time

import mpmath
from mpmath import mp, mpf

from fokker_planck import Stationary, gauss_legendre, peak
from refcommon import s, write_table

# (xi, h): normal, critical and ordered phases at small h, and a large h (power-law tail).
CASES = [
    (0.5, 1e-3),   # normal
    (0.0, 0.5),    # normal, no cooling, power-law tail phi^-2.875
    (0.9, 1e-2),   # normal, delta = -1 (edge of the critical domain)
    (1.0, 1e-4),   # critical
    (1.0, 1e-2),   # critical, larger h
    (1.2, 1e-2),   # ordered, delta = 2
    (1.5, 1e-3),   # ordered
    (2.0, 0.1),    # ordered, large h
    (0.99, 1e-4),  # critical domain, delta = -1
]

# (dps, degree, Gauss nodes, panel step in units of the peak width, largest panel, tail).
SETTINGS = [
    (50, 14, 36, mpf(1) / 4, 3, 90),
    (70, 20, 48, mpf(1) / 6, 2, 115),
]


class MaxEntropy(Stationary):
    """(3.4)'s dU/dx = phi A/D and 1/kappa = phi/D, from fokker_planck.py's Stationary.du."""

    def __init__(self, xi, h):
        self.xi, self.h = mpf(xi), mpf(h)


class Laguerre:
    """A = c phi - h n, D = (2/3) h n phi: dU/dx = 3 c phi/(2 h n) - 3/2, kappa = (2/3) h n; lambda1 = c."""

    def __init__(self, c, hn):
        self.c, self.hn = mpf(c), mpf(hn)

    def du(self, x):
        return 3 * self.c * mpmath.exp(x) / (2 * self.hn) - mpf(3) / 2, 3 / (2 * self.hn)


class Rule:
    """The m-point Gauss-Legendre rule with its integration matrix, and the degree-n hierarchical
    basis [ (1-t)/2, B_2 ... B_n, (1+t)/2 ] with its t-derivatives at the nodes."""

    def __init__(self, n, m):
        self.n = n
        self.t, self.w, self.S = gauss_legendre(m)
        self.val, self.der = [], []
        for t in self.t:
            P = [mpf(1), t]
            for k in range(1, n):
                P.append(((2 * k + 1) * t * P[k] - k * P[k - 1]) / (k + 1))
            v = [(1 - t) / 2] + [(P[j] - P[j - 2]) / mpmath.sqrt(2 * (2 * j - 1)) for j in range(2, n + 1)]
            d = [mpf(-1) / 2] + [mpmath.sqrt(mpf(2 * j - 1) / 2) * P[j - 1] for j in range(2, n + 1)]
            self.val.append(v + [(1 + t) / 2])
            self.der.append(d + [mpf(1) / 2])


def panel_nodes(c, rule, a, b, ua):
    """Nodes x, U(x), p and w at the Gauss nodes of [a, b] given U(a) = ua; and U(b), max |dU/dx|."""
    half, mid = (b - a) / 2, (a + b) / 2
    xs = [mid + half * t for t in rule.t]
    vals = [c.du(x) for x in xs]
    m = len(xs)
    u = [ua + half * sum(rule.S[i][j] * vals[j][0] for j in range(m)) for i in range(m)]
    ub = ua + half * sum(wj * v[0] for wj, v in zip(rule.w, vals))
    p = [mpmath.exp(-ui - x) for ui, x in zip(u, xs)]
    w = [mpmath.exp(-ui) * v[1] for ui, v in zip(u, vals)]
    return ub, (a, b, p, w)


def panels(c, rule, step0, wmax, tail):
    """The panels covering the weights down to e^-tail (module docstring), left to right, each as
    (a, b, p at the nodes, w at the nodes)."""
    xm, width = peak(c.du, mpf(-80), mpf(40), mpf(10) ** (-12))
    lw0 = mpmath.log(c.du(xm)[1])
    out = {1: [], -1: []}
    for sign in (1, -1):
        x, u, step = xm, mpf(0), width * step0
        while True:
            du = abs(c.du(x)[0])
            step = min(step, 3 / du) if du > 0 else step
            nx = x + sign * step
            a, b = (x, nx) if sign > 0 else (nx, x)
            if sign > 0:
                nu, pan = panel_nodes(c, rule, a, b, u)
            else:
                ub, _ = panel_nodes(c, rule, a, b, mpf(0))
                nu = u - ub
                _, pan = panel_nodes(c, rule, a, b, nu)
            out[sign].append(pan)
            x, u = nx, nu
            fall_w = u - mpmath.log(c.du(x)[1]) + lw0
            # -ln of p (right) and of p phi^2 (left) relative to their values at the peak.
            fall_p = u + sign * (x - xm)
            if fall_w > tail and fall_p > tail:
                break
            step = min(step * mpf(1.15), mpf(wmax))
    return out[-1][::-1] + out[1]


def assemble(pans, rule):
    """Banded K and M (row i holds entries (i, i + k), k = 0 .. n) of the global basis: vertex 0,
    bubbles of panel 0, vertex 1, ... (panel k's dofs are k n ... k n + n)."""
    n = rule.n
    size = n * len(pans) + 1
    K = [[mpf(0)] * (n + 1) for _ in range(size)]
    M = [[mpf(0)] * (n + 1) for _ in range(size)]
    for k, (a, b, p, w) in enumerate(pans):
        half = (b - a) / 2
        base = k * n
        for q, wq in enumerate(rule.w):
            kp = wq * p[q] / half
            mw = wq * w[q] * half
            dv, vv = rule.der[q], rule.val[q]
            for i in range(n + 1):
                ki, mi = kp * dv[i], mw * vv[i]
                for j in range(i, n + 1):
                    K[base + i][j - i] += ki * dv[j]
                    M[base + i][j - i] += mi * vv[j]
    return K, M


def ldlt(K, M, sigma):
    """LDL^T of the banded K - sigma M: (L rows as {j: l_ij}, d)."""
    size, n = len(K), len(K[0]) - 1
    L, d = [None] * size, [None] * size
    for i in range(size):
        row = {}
        for j in range(max(0, i - n), i):
            # a_ij - sum_k l_ik d_k l_jk
            acc = K[j][i - j] - sigma * M[j][i - j]
            for kk, lik in row.items():
                ljk = L[j].get(kk)
                if ljk is not None:
                    acc -= lik * d[kk] * ljk
            row[j] = acc / d[j]
        di = K[i][0] - sigma * M[i][0] - sum(lik * lik * d[kk] for kk, lik in row.items())
        L[i], d[i] = row, di
    return L, d


def solve(L, d, rhs):
    size = len(d)
    y = list(rhs)
    for i in range(size):
        y[i] -= sum(lij * y[j] for j, lij in L[i].items())
    y = [yi / di for yi, di in zip(y, d)]
    for i in reversed(range(size)):
        for j, lij in L[i].items():
            y[j] -= lij * y[i]
    return y


def matvec(A, v):
    size, n = len(A), len(A[0]) - 1
    out = [mpf(0)] * size
    for i in range(size):
        out[i] += A[i][0] * v[i]
        for k in range(1, n + 1):
            if i + k < size:
                out[i] += A[i][k] * v[i + k]
                out[i + k] += A[i][k] * v[i]
    return out


def dot(a, b):
    return mpmath.fsum(x * y for x, y in zip(a, b))


def lambda1(c, setting):
    dps, n, m, step0, wmax, tail = setting
    with mp.workdps(dps):
        rule = Rule(n, m)
        pans = panels(c, rule, step0, wmax, tail)
        K, M = assemble(pans, rule)
        size = len(K)
        one = [mpf(1) if i % n == 0 else mpf(0) for i in range(size)]
        Mone = matvec(M, one)
        mass = dot(one, Mone)

        def project(v):
            f = dot(v, Mone) / mass
            return [vi - f * oi for vi, oi in zip(v, one)]

        def rayleigh(v):
            return dot(v, matvec(K, v)) / dot(v, matvec(M, v))

        def below(sigma):
            """The number of eigenvalues below sigma (Sylvester: negative pivots of K - sigma M)."""
            return sum(1 for di in ldlt(K, M, sigma)[1] if di < 0)

        # A bracket [lo, hi] holding lambda1 and no other eigenvalue (0 < lo: below(lo) = 1,
        # below(hi) = 2), by bisection from the Rayleigh quotient of the interpolant of phi
        # (an upper bound of lambda1), down to 1e-3 relative.
        verts = [pans[0][0]] + [pan[1] for pan in pans]
        v = project([mpmath.exp(verts[i // n]) if i % n == 0 else mpf(0) for i in range(size)])
        lo, hi = mpf(0), rayleigh(v) * (1 + mpf(10) ** (-10))
        count_hi = below(hi)
        while count_hi != 2 or hi - lo > hi / 1000:
            mid = (lo + hi) / 2
            c = below(mid)
            if c <= 1:
                lo = mid
            else:
                hi, count_hi = mid, c
        # Inverse iteration at the bracket's centre, then Rayleigh quotient iteration.
        L, d = ldlt(K, M, (lo + hi) / 2)
        for _ in range(4):
            v = project(solve(L, d, matvec(M, v)))
            top = max(v, key=abs)
            v = [vi / top for vi in v]
        lam = rayleigh(v)
        for _ in range(12):
            L, d = ldlt(K, M, lam)
            v = project(solve(L, d, matvec(M, v)))
            top = max(v, key=abs)
            v = [vi / top for vi in v]
            new = rayleigh(v)
            done = abs(new / lam - 1) < mpf(10) ** (-dps + 8)
            lam = new
            if done:
                break
        else:
            raise RuntimeError("Rayleigh quotient iteration did not converge")
        counts = [below(lam * (1 + f)) for f in (mpf(-1e-8), mpf(1e-8))]
        assert counts == [1, 2], ("not lambda1: negative pivots", counts)
        return lam, size


def check_laguerre():
    for setting in SETTINGS:
        lam, _ = lambda1(Laguerre(0.5, 1e-3), setting)
        with mp.workdps(setting[0]):
            err = abs(lam / mpf(0.5) - 1)
        print(f"Laguerre case at dps {setting[0]}: lambda1 rel err {mpmath.nstr(err, 3)}")
        assert err < mpf(10) ** (-30), err


def case(xi, h):
    t0 = time.time()
    (l1, n1), (l2, n2) = (lambda1(MaxEntropy(xi, h), st) for st in SETTINGS)
    with mp.workdps(70):
        err = abs(l1 / l2 - 1)
    print(f"xi={xi!r} h={h!r}: lambda1 {mpmath.nstr(l2, 32)} ({n1} and {n2} dofs; settings agree to "
          f"{mpmath.nstr(err, 3)}; {time.time() - t0:.0f} s)", flush=True)
    assert err < mpf(10) ** (-30), (xi, h, err)
    return {"xi": xi, "h": h, "rate": s(l2)}, err


if __name__ == "__main__":
    start = time.time()
    check_laguerre()
    rows = [case(xi, h) for xi, h in CASES]
    worst = max(e for _, e in rows)
    print(f"worst agreement {mpmath.nstr(worst, 3)}; {time.time() - start:.0f} s in all")
    write_table(
        "fokker_planck_rate",
        "Relaxation rate lambda1 (smallest nonzero eigenvalue of -L) of the Fokker-Planck "
        "equation (3.4) with the maximum-entropy gamma*, n1*, n2* (b6a-b6c), zero flux at "
        "phi = 0 and oo, for exact double (xi, h): Rayleigh-Ritz hp finite elements in ln(phi), "
        "two independent resolutions agreeing to 1e-30.",
        [r for r, _ in rows],
        70,
    )
