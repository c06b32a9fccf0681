"""Reference table relaxation.json: the relaxation phi(s) of (2.7) and its Lyapunov decay (2.24b).

For each case (xi, h, phi0: exact doubles) and each time s (exact doubles, in increasing order):
  delta_phi(s)         = phi(s) - phi_s,
  delta_free_energy(s) = Phi(xi, h; phi(s)) - Phi(xi, h; phi_s)       (2.12 with phi free),
and phi_s itself (2.8a) and 1/tau* (2.26).

Method: the exact solution in closed form (independent of the Rust code, which integrates a
factored rate numerically). In u = sqrt(1+phi) the flow (2.7) is a rational ODE,
    dphi/ds = h (1+phi)^(3/2) - (sqrt(1+phi) - xi) phi = P(u),
    P(u) = (h-1) u^3 + xi u^2 + u - xi,      ds = 2u du / P(u),
so s(u) is elementary: with the roots r_k of the cubic P (u_s = sqrt(1+phi_s) is the stable one),
    2u/P(u) = sum_k A_k/(u - r_k),   A_k = 2 r_k / ((h-1) prod_{j != k} (r_k - r_j)),
    s(u) = sum_k A_k [log(u - r_k) - log(u0 - r_k)]     (complex roots come in conjugate pairs;
                                                        the real part is taken),
and at h = 0, xi = 1, where u_s = 1 is a double root, P = -(u-1)^2 (u+1) and
    s(u) = -1/2 log|u-1| + 1/(u-1) + 1/2 log(u+1) - (the same at u0)      (the power law 2/s).
The time s is found for each requested s by safeguarded Newton in y = log|u - u_s|, the variable in
which s is smooth at both ends; delta_phi = (u - u_s)(u + u_s), and delta_free_energy by direct
subtraction of (2.12) written in u. Nothing is integrated numerically, so DPS digits buy the
cancellations (A_k ~ 1e150 when two roots are 1e-150 apart; 300 decades in delta_free_energy).

Special cases: phi0 = phi_s is at rest; phi0 = 0 with h = 0 and xi > 1 sits on the unstable fixed
point u = 1 (a root of P): phi(s) = 0 for all s.

Times: s = 0, a log grid from min(1e-2, s_max/1e4) and a linear grid, both up to s_max, the time at
which delta_free_energy falls to 1e-300 (capped at 1e95 for the slow power laws), each rounded to
a double (the double is then the exact input).

Checks (the script fails unless all hold):
  * the partial fractions: sum_k A_k/(u - r_k) = 2u/P(u), with P evaluated directly, at three u per
    case, to 1e-60 relative;
  * an independent quadrature: s(t_k) - s(t_j) for the two times at the middle of the grid,
    recomputed by mpmath.quad of 2u/P(u) du (P evaluated directly) in v = log|u - r|, r the
    nearest real root, to 1e-40 relative;
  * the whole table recomputed at DPS + 40 digits agrees to 1e-25 relative.
So every stored value is correct to >= 25 digits (stored with 30).
"""
import multiprocessing
import sys

import mpmath as mp

import refcommon

DPS = 520  # 300 decades of cancellation in delta_free_energy, 150 in the A_k, + 70 spare
FLOOR = mp.mpf("1e-300")
S_CAP = mp.mpf("1e95")

# (xi, h, phi0): normal, critical, ordered; h = 0 on both sides and at xi = 1 (power law);
# h at 1e-300 and near 1; xi within 1e-12 of 1 and xi = 1e6; phi0 in {0, 1e-4, 1e-3, 1, 1e3};
# the dashboard's default point and the benchmark's cases.
CASES = [
    (0.5, 0.1, 1.0),
    (0.0, 0.5, 1e3),
    (1.0, 1e-8, 1.0),
    (2.0, 0.1, 0.0),
    (0.5, 0.0, 1.0),
    (0.0, 0.0, 1e3),
    (1.0, 0.0, 1.0),
    (2.0, 0.0, 1e3),
    (2.0, 0.0, 0.0),
    (2.0, 0.0, 1e-3),
    (1.0, 1e-300, 1.0),
    (1.5, 1e-300, 0.0),
    (1e6, 0.5, 1.0),
    (1e6, 1e-300, 0.0),
    (1e3, 1.0 - 1e-9, 1e3),
    (0.5, 1.0 - 1e-9, 1.0),
    (1.0 + 1e-12, 0.0, 1.0),
    (1.0 - 1e-12, 1e-8, 1e3),
    (0.9, 1e-8, 0.0),
    (0.9, 1e-2, 1.0),
    (1.0, 1e-4, 1.0),
    (1.5, 1e-4, 1.0),
    (3.0, 0.2, 1e-4),
]


def cubic(xi, h, u):
    """P(u) = dphi/ds (2.7) at phi = u^2 - 1, evaluated directly."""
    return ((h - 1) * u + xi) * u * u + u - xi


def stable_root(xi, h):
    """u_s = sqrt(1 + phi_s) (2.8a): the root of P above max(1, xi), where P > 0."""
    if h == 0:
        return max(mp.mpf(1), xi)
    lo = max(mp.mpf(1), xi)
    hi = 2 * lo
    while cubic(xi, h, hi) > 0:
        hi *= 2
    while hi - lo > lo * mp.mpf(10) ** (-mp.mp.dps + 10):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if cubic(xi, h, mid) > 0 else (lo, mid)
    u = (lo + hi) / 2
    for _ in range(3):  # Newton polishes the last digits
        u -= cubic(xi, h, u) / ((3 * (h - 1) * u + 2 * xi) * u + 1)
    return u


def free_energy(xi, h, u):
    """(2.12) with phi = u^2 - 1 free: (1-h) phi - ln(1+phi) - 2 xi ((2+phi)/sqrt(1+phi) - 2)."""
    return (1 - h) * (u * u - 1) - 2 * mp.log(u) - 2 * xi * ((1 + u * u) / u - 2)


def inv_tau(xi, ps):
    """(2.26)."""
    return (mp.sqrt(1 + ps) - xi * (1 - ps / 2)) / (1 + ps)


class Solution:
    """s(y) and ds/dy in closed form, y = log|u - u_s|, for a start u0 != u_s:

        s(y) = lin (y - y0) + pole (1/(u - u_s) - 1/(u0 - u_s))
               + sum_k A_k [log(u - r_k) - log(u0 - r_k)]     (r_k the roots other than u_s).
    """

    def __init__(self, xi, h, us, u0):
        self.us, self.u0 = us, u0
        self.sigma = 1 if u0 > us else -1
        self.y0 = mp.log(abs(u0 - us))
        if h == 0 and xi == 1:
            self.lin, self.pole, self.others = mp.mpf(-0.5), mp.mpf(1), [(mp.mpf(0.5), mp.mpf(-1))]
        else:
            if h == 0:
                rest = [r for r in (xi, mp.mpf(1), mp.mpf(-1)) if r != us]
            else:
                # Deflate P by (u - u_s): q2 u^2 + q1 u + q0, then polish its roots on P itself.
                q2 = h - 1
                q1 = xi + us * q2
                q0 = 1 + us * q1
                d = mp.sqrt(mp.mpc(q1 * q1 - 4 * q2 * q0))
                rest = [(-q1 + d) / (2 * q2), (-q1 - d) / (2 * q2)]
                for _ in range(3):
                    rest = [r - cubic(xi, h, r) / ((3 * (h - 1) * r + 2 * xi) * r + 1) for r in rest]
                rest = [r.real if abs(r.imag) <= abs(r) * mp.eps * 1e6 else r for r in rest]
            roots = [us] + rest
            a = [2 * r / ((h - 1) * mp.fprod(r - q for q in roots if q is not r)) for r in roots]
            self.lin, self.pole = mp.re(a[0]), mp.mpf(0)
            self.others = list(zip(a[1:], rest))
        self.base = [mp.log(u0 - r) if isinstance(r, mp.mpc) else mp.log(abs(u0 - r))
                     for _, r in self.others]

    def u(self, y):
        return self.us + self.sigma * mp.exp(y)

    def s(self, y):
        u = self.u(y)
        total = self.lin * (y - self.y0) + self.pole * (1 / (u - self.us) - 1 / (self.u0 - self.us))
        for (a, r), b in zip(self.others, self.base):
            lg = mp.log(u - r) if isinstance(r, mp.mpc) else mp.log(abs(u - r))
            total += a * (lg - b)
        return mp.re(total)

    def dsdy(self, y):
        u = self.u(y)
        d = u - self.us
        total = self.lin - self.pole / d + sum(a * d / (u - r) for a, r in self.others)
        return mp.re(total)

    def time_to_y(self, t, lo, hi):
        """The y in [lo, hi] with s(y) = t (s decreases in y): Newton kept inside the bracket."""
        y = hi if t == 0 else (lo + hi) / 2
        tol = mp.mpf(10) ** (-mp.mp.dps + 40)
        for _ in range(2000):
            f = self.s(y) - t
            if f > 0:
                lo = y
            else:
                hi = y
            step = f / self.dsdy(y)
            nxt = y - step
            if not lo < nxt < hi:
                nxt = (lo + hi) / 2
            if abs(nxt - y) <= tol * max(1, abs(y)):
                return nxt
            y = nxt
        raise RuntimeError(f"no convergence at s = {t}")


def trajectory(xi, h, phi0, extra, times=None):
    """(phi_s, 1/tau, times, rows, checks) with rows = [(delta_phi, delta_free_energy)] and
    checks the identity and quadrature checks as ratios to their tolerances (<= 1 passes)."""
    with mp.workdps(DPS + extra):
        xi, h, phi0 = mp.mpf(xi), mp.mpf(h), mp.mpf(phi0)
        us = stable_root(xi, h)
        ps = us * us - 1
        f_min = free_energy(xi, h, us)
        u0 = mp.sqrt(1 + phi0)

        def row(u):
            return (u - us) * (u + us), free_energy(xi, h, u) - f_min

        if u0 == us or (h == 0 and phi0 == 0):
            times = times or [mp.mpf(0), mp.mpf(1), mp.mpf("1e15")]
            return ps, inv_tau(xi, ps), times, [row(u0) for _ in times], []
        sol = Solution(xi, h, us, u0)

        # The partial fractions against P evaluated directly, at u0, midway and close to u_s.
        checks = []
        for u in (u0, (u0 + us) / 2, us + (u0 - us) * mp.mpf("1e-50")):
            y = mp.log(abs(u - us))
            checks.append(abs(sol.dsdy(y) / (u - us) / (2 * u / cubic(xi, h, u)) - 1) * 10**60)

        # y_floor: delta_free_energy = FLOOR (it grows with y); s_max = s(y_floor), capped.
        lo = sol.y0
        while row(sol.u(lo))[1] >= FLOOR:
            lo -= 10
        hi = sol.y0
        for _ in range(400):
            mid = (lo + hi) / 2
            lo, hi = (lo, mid) if row(sol.u(mid))[1] >= FLOOR else (mid, hi)
        y_floor = hi
        s_max = min(sol.s(y_floor), S_CAP)
        if times is None:
            t0 = min(mp.mpf("1e-2"), s_max / 10**4)
            logs = [t0 * (s_max / t0) ** (mp.mpf(k) / 11) for k in range(12)]
            lins = [s_max * k / 10 for k in range(1, 11)]
            times = sorted({mp.mpf(float(t)) for t in [mp.mpf(0)] + logs + lins})
        y_low = y_floor - 1
        while sol.s(y_low) < times[-1]:
            y_low -= 10
        ys = [sol.time_to_y(t, y_low, sol.y0) for t in times]
        rows = [row(sol.u(y)) for y in ys]

        # Independent check: s(t_k) - s(t_j) for the two times at the middle of the grid by
        # quadrature of 2u/P(u) du, P evaluated directly (at the digits its cancellation needs),
        # in v = log|u - r| for the real root r nearest to the segment, where it is smooth.
        j = len(ys) // 2
        (uj, tj), (uk, tk) = (sol.u(ys[j]), times[j]), (sol.u(ys[j + 1]), times[j + 1])
        real = [us] + [r for _, r in sol.others if not isinstance(r, mp.mpc)]
        r = min(real, key=lambda r: min(abs(uj - r), abs(uk - r)))
        sg = 1 if uj > r else -1
        scale = max((1 - h + xi) * u**3 + u + xi for u in (uj, uk))
        lost = int(-mp.log10(min(abs(cubic(xi, h, u)) for u in (uj, uk)) / scale)) + 1
        with mp.workdps(60 + max(lost, 0)):
            vj, vk = mp.log(abs(uj - r)), mp.log(abs(uk - r))
            n = int(abs(vk - vj)) + 1
            cuts = [vj + (vk - vj) * i / n for i in range(n + 1)]
            quad = mp.quad(lambda v: (lambda u: 2 * u * (u - r) / cubic(xi, h, u))(r + sg * mp.exp(v)),
                           cuts)
            checks.append(abs(quad / (tk - tj) - 1) * 10**40)
        return ps, inv_tau(xi, ps), times, rows, checks


def run(case):
    """The case at the table's precision, checked at 40 more digits and by the checks above."""
    xi, h, phi0 = case
    ps, it, times, rows, checks = trajectory(xi, h, phi0, 0)
    ps2, it2, _, rows2, _ = trajectory(xi, h, phi0, 40, times)

    def rel(a, b):
        return mp.mpf(0) if a == b else abs((a - b) / b)

    errs = [rel(ps, ps2), rel(it, it2)]
    for (d, f), (d2, f2) in zip(rows, rows2):
        errs += [rel(d, d2), rel(f, f2)]
    e = max(errs)
    c = max(checks, default=mp.mpf(0))
    print(f"xi={xi!r} h={h!r} phi0={phi0!r}: {len(times)} times, s_max={mp.nstr(times[-1], 5)},"
          f" precision check {mp.nstr(e, 3)}, identity check {mp.nstr(c, 3)}",
          file=sys.stderr, flush=True)
    row = {
        "xi": xi, "h": h, "phi0": phi0,
        "phi_s": refcommon.s(ps), "inv_tau": refcommon.s(it),
        "points": [
            {"s": float(t), "delta_phi": refcommon.s(d), "delta_free_energy": refcommon.s(f)}
            for t, (d, f) in zip(times, rows)
        ],
    }
    return row, e, c


def main():
    with multiprocessing.Pool(2) as pool:
        results = pool.map(run, CASES)
    cases = [row for row, _, _ in results]
    worst = max(e for _, e, _ in results)
    identity = max(c for _, _, c in results)
    if worst > mp.mpf("1e-25") or identity > 1:
        raise SystemExit(f"self-check failed: precision {mp.nstr(worst, 3)}, "
                         f"identities {mp.nstr(identity, 3)}")
    refcommon.write_table(
        "relaxation",
        "Relaxation (2.7) from phi0 at exact double times s: delta_phi = phi(s) - phi_s and "
        "delta_free_energy = Phi(phi(s)) - Phi(phi_s) (2.12, 2.24b); also phi_s (2.8a) and 1/tau* "
        "(2.26). Exact solution in closed form (partial fractions of 2u/P(u), u = sqrt(1+phi)), "
        "checked against a quadrature and at 40 more digits "
        f"(to {mp.nstr(worst, 2)} relative).",
        cases,
        DPS,
    )


if __name__ == "__main__":
    main()
