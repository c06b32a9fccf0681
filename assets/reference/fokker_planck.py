"""Reference table fokker_planck.json: the stationary solution of the Fokker-Planck equation (3.4).

Equation (3.4), written as dP/ds = d/dphi [A P + d/dphi (D P)] with
    A(phi) = phi (gamma*(phi) - xi*) - h n1*(phi),
    D(phi) = h [ (2/3) phi n1*(phi) + (4/5) phi^2 n2*(phi) ],
has the zero-flux stationary solution D P_s = C exp(-U), U' = A/D.  In x = ln(phi),
    dU/dx = phi A/D = (phi (gamma* - xi*) - h n1*) / (h [(2/3) n1* + (4/5) phi n2*]),
which is smooth and bounded (-> -3/2 as phi -> 0, -> 3(1-h)/(4h) as phi -> oo), and
    P_s(phi) dphi = exp(-U) / (h [(2/3) n1* + (4/5) phi n2*]) dx.
The table gives, for exact double inputs (xi, h), the stationary mean phi_s = <phi> and width
sqrt(<phi^2> - <phi>^2).

gamma*, n1*, n2* are this script's own implementation of the closed forms (b6a)-(b6c) of the
maximum-entropy fluid, evaluated at a working precision raised by 2.5*|log10(phi)| + 20 digits so
that the phi^(-5/2) cancellation at small phi costs nothing.  From the minimum of U (the root of
A, by bisection) the script marches outward in x over panels of width w/4 (w = the peak's width in
x from the curvature of U), growing by 1.15 per panel up to 1/2, until U - U_min > 100 on both
sides for the integrands of all three moments (phi^2 P_s, the slowest on the right, included),
so the neglected tails are below e^-100 ~ 1e-43 relative.  On each panel an n-point
Gauss-Legendre rule gives the moments int phi^k P_s dphi, k = 0, 1, 2, with U at the nodes from
the Gauss collocation integration matrix (spectral integration of the interpolant of dU/dx).

Self-check: every case is computed twice, at dps 50 with 24 nodes, panels of w/4 and tails cut at
e^-100, and at dps 70 with 32 nodes, panels of w/6 and tails cut at e^-120; the script stops unless both agree to 1e-32 relative, so every
stored 30-digit value is correct to all its digits.
"""
import mpmath
from mpmath import mp, mpf

from refcommon import s, write_table

# (xi, h): the three regimes (normal, critical, ordered), and neighbours.
CASES = [
    (0.5, 1e-3),   # normal
    (0.0, 1e-2),   # normal, no cooling
    (0.9, 1e-3),   # normal, near critical
    (0.5, 0.3),    # normal, large h (power-law tail)
    (1.0, 1e-4),   # critical
    (1.0, 1e-3),   # critical
    (1.01, 1e-4),  # critical domain, delta = 1
    (0.99, 1e-4),  # critical domain, delta = -1
    (1.5, 1e-3),   # ordered
    (1.1, 1e-3),   # ordered, near critical
    (3.0, 1e-2),   # ordered, deep
    (1.5, 1e-5),   # ordered, very sharp
]


def kinetic(phi):
    """(gamma*, n1*, n2*) of the maximum-entropy fluid, closed forms (b6a)-(b6c)."""
    extra = int(max(0, -2.5 * mpmath.log10(phi))) + 20
    with mp.workdps(mp.dps + extra):
        p = mpf(phi)
        e = mpmath.erf(mpmath.sqrt(3 * p / 2))
        ex = mpmath.exp(-3 * p / 2)
        c = mpmath.sqrt(2 * mpmath.pi / 3)
        g = (1 + 3 * p) * ex / (8 * p) - c * (1 - 6 * p - 9 * p**2) * e / (16 * p**1.5)
        n1 = (5 + 3 * p) * ex / 8 + mpmath.sqrt(2 * mpmath.pi / (3 * p)) * (3 + 18 * p + 9 * p**2) * e / 16
        n2 = (5 * (-1 + 2 * p + 3 * p**2) * ex / (48 * p**2)
              + 5 * c * (1 - 3 * p + 9 * p**2 + 9 * p**3) * e / (96 * p**2.5))
    return +g, +n1, +n2


def gauss_legendre(n):
    """Nodes t, weights w of the n-point Gauss-Legendre rule on [-1, 1], and the integration
    matrix S[i][j] = int_{-1}^{t_i} l_j(t) dt of the Lagrange basis l_j on the nodes (from the
    Legendre expansion l_j = sum_k (2k+1)/2 w_j P_k(t_j) P_k and int P_k = (P_{k+1} - P_{k-1})/(2k+1)),
    so that sum_j S[i][j] f(t_j) integrates the interpolant of f from -1 to t_i."""
    t, w = [], []
    for i in range(1, n + 1):
        x = mpmath.cos(mpmath.pi * (i - mpf(1) / 4) / (n + mpf(1) / 2))
        for _ in range(100):
            p, dp = mpmath.legendre(n, x), mpmath.diff(lambda y: mpmath.legendre(n, y), x)
            dx = p / dp
            x -= dx
            if abs(dx) < mpf(10) ** (-mp.dps - 5):
                break
        dp = mpmath.diff(lambda y: mpmath.legendre(n, y), x)
        t.append(x)
        w.append(2 / ((1 - x**2) * dp**2))
    P = [[mpmath.legendre(k, x) for k in range(n + 1)] for x in t]
    S = [[w[j] * ((t[i] + 1) / 2 + sum(P[j][k] * (P[i][k + 1] - P[i][k - 1]) for k in range(1, n)) / 2)
          for j in range(n)] for i in range(n)]
    return t, w, S


def peak(du, lo, hi, tol):
    """The minimum x_m of U in x = ln(phi) (the root of A, i.e. of dU/dx = du(x)[0], by bisection
    in [lo, hi] to tol) and the width of the peak of e^-U there, 1/sqrt(U''(x_m)), with U'' by a
    central difference of step tol."""
    while hi - lo > tol:
        mid = (lo + hi) / 2
        if du(mid)[0] < 0:
            lo = mid
        else:
            hi = mid
    xm = (lo + hi) / 2
    return xm, 1 / mpmath.sqrt((du(xm + tol)[0] - du(xm - tol)[0]) / (2 * tol))


class Stationary:
    def __init__(self, xi, h, nodes, step):
        self.xi, self.h = mpf(xi), mpf(h)
        self.t, self.w, self.S = gauss_legendre(nodes)
        self.step = step

    def du(self, x):
        """dU/dx = phi A / D and the weight phi / D."""
        p = mpmath.exp(x)
        g, n1, n2 = kinetic(p)
        dh = self.h * (2 * n1 / 3 + 4 * p * n2 / 5)
        return (p * (g - self.xi) - self.h * n1) / dh, 1 / dh

    def panel(self, a, b, ua):
        """U(b) and the three moments int_a^b phi^k exp(-U) phi/D dx, with U(a) = ua."""
        half, mid = (b - a) / 2, (a + b) / 2
        xs = [mid + half * t for t in self.t]
        vals = [self.du(x) for x in xs]
        u = [ua + half * sum(self.S[i][j] * vals[j][0] for j in range(len(xs))) for i in range(len(xs))]
        ub = ua + half * sum(wj * v[0] for wj, v in zip(self.w, vals))
        m = [half * sum(wi * mpmath.exp(k * x - ui) * v[1] for wi, x, ui, v in zip(self.w, xs, u, vals))
             for k in range(3)]
        return ub, m

    def solve(self, tail):
        xm, w = peak(self.du, mpf(-60), mpf(40), mpf(10) ** (-10))
        m = [mpf(0)] * 3
        for sign in (1, -1):
            # March until the integrand of every moment (the second one decays slowest on the
            # right) has fallen below e^-tail of its value at the peak.
            x, u, step = xm, mpf(0), w * self.step
            lq0 = mpmath.log(self.du(xm)[1])
            while u + lq0 - mpmath.log(self.du(x)[1]) - (2 * (x - xm) if sign > 0 else 0) < tail:
                nx = x + sign * step
                a, b = (x, nx) if sign > 0 else (nx, x)
                if sign > 0:
                    nu, dm = self.panel(a, b, u)
                else:
                    # U(b) = u known: integrate from a with U(a) = u - int_a^b dU.
                    ub, _ = self.panel(a, b, mpf(0))
                    nu = u - ub
                    _, dm = self.panel(a, b, nu)
                m = [mk + dk for mk, dk in zip(m, dm)]
                x, u = nx, nu
                step = min(step * mpf(1.15), mpf(1) / 2)
        mean = m[1] / m[0]
        width = mpmath.sqrt(m[2] / m[0] - mean**2)
        return mean, width


def case(xi, h):
    results = []
    for dps, nodes, step, tail in ((50, 24, mpf(1) / 4, 100), (70, 32, mpf(1) / 6, 120)):
        with mp.workdps(dps):
            mean, width = Stationary(xi, h, nodes, step).solve(tail)
        results.append((mean, width))
    with mp.workdps(70):
        (m1, w1), (m2, w2) = results
        for a, b in ((m1, m2), (w1, w2)):
            err = abs(a / b - 1)
            assert err < mpf(10) ** (-32), (xi, h, err)
        print(f"xi={xi!r} h={h!r}: mean {mpmath.nstr(m2, 20)} width {mpmath.nstr(w2, 20)}"
              f" (methods agree to {mpmath.nstr(max(abs(m1 / m2 - 1), abs(w1 / w2 - 1)), 3)})")
        return {"xi": xi, "h": h, "mean": s(m2), "width": s(w2)}


if __name__ == "__main__":
    write_table(
        "fokker_planck",
        "Stationary solution of the Fokker-Planck equation (3.4) with the maximum-entropy "
        "gamma*, n1*, n2* (b6a-b6c): mean <phi> and width sqrt(<phi^2> - <phi>^2) of "
        "P_s = C exp(-int A/D) / D, for exact double (xi, h).",
        [case(xi, h) for xi, h in CASES],
        70,
    )
