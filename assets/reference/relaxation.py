"""Reference table relaxation.json: the relaxation phi(s) of (2.7) and its Lyapunov decay (2.24b).

For each case (xi, h, phi0: exact doubles) and each time s (exact doubles, in increasing order):
  delta_phi(s)         = phi(s) - phi_s,
  delta_free_energy(s) = Phi(xi, h; phi(s)) - Phi(xi, h; phi_s)       (2.12 with phi free),
and phi_s itself (2.8a) and 1/tau* (2.26).

Method (independent of the Rust code, which uses a factored rate and a Runge-Kutta integrator):
  * phi_s: the root of phi (sqrt(1+phi) - xi) - h (1+phi)^(3/2) = 0 with sqrt(1+phi) > xi, found by
    bisection then Newton at the working precision (h = 0: phi_s = max(0, xi^2 - 1) exactly).
  * the trajectory by the exact implicit solution of the autonomous ODE
        dphi/ds = F(phi) = h (1+phi)^(3/2) - ((1+phi)^(1/2) - xi) phi                 (2.7)
    s(y) = int dy' (ds/dy'), in a variable y that stays smooth at both ends:
        phi0 > phi_s: y = -ln(phi - phi_s),          ds/dy = -(phi - phi_s)/F(phi),
        phi0 < phi_s: y = ln(phi/(phi_s - phi)),     ds/dy = phi (phi_s - phi)/(phi_s F(phi)),
    F evaluated by the formula above (the cancellation near phi_s is beaten by the working
    precision). The integral is accumulated by tanh-sinh quadrature (mpmath.quad) over unit
    intervals of y, and each requested s is found by Newton's method in y (ds/dy is known).
  * delta_free_energy by direct subtraction of (2.12) at DPS_PHI digits (more than the 300
    decades of cancellation).
  * phi0 = 0 with h = 0 and xi > 1: phi = 0 is a fixed point (F(0) = h); phi(s) = 0 for all s.

Times: s = 0, a log grid from min(1e-2, s_max/1e4) and a linear grid, both up to s_max, the time at which
delta_free_energy first falls below 1e-300 (capped at 1e95 for the slow power laws).

Checks: the whole table is computed twice, at (DPS, DPS_PHI) and at (DPS + 40, DPS_PHI + 40),
with the quadrature accumulated over a different y grid (unit and 0.7 intervals); the script fails
unless every stored value agrees to 1e-25 relative. So every value is correct to >= 25 digits
(stored with 30).
"""
import multiprocessing
import sys

import mpmath as mp

import refcommon

DPS = 220       # trajectory: delta_phi down to ~1e-150 relative to phi_s needs ~150 + 60 digits
DPS_PHI = 420   # delta_free_energy by subtraction: 300 decades of cancellation + 60 + margin
FLOOR = mp.mpf("1e-300")
S_CAP = mp.mpf("1e95")

# (xi, h, phi0): normal, critical, ordered; h = 0 on both sides and at xi = 1 (power law);
# h at 1e-300 and near 1; xi within 1e-12 of 1 and xi = 1e6; phi0 in {0, 1, 1e3}.
CASES = [
    (0.5, 0.1, 1.0),
    (0.0, 0.5, 1e3),
    (1.0, 1e-8, 1.0),
    (2.0, 0.1, 0.0),
    (0.5, 0.0, 1.0),
    (1.0, 0.0, 1.0),
    (2.0, 0.0, 1e3),
    (2.0, 0.0, 0.0),
    (2.0, 0.0, 1e-3),
    (1.0, 1e-300, 1.0),
    (1.5, 1e-300, 0.0),
    (1e6, 0.5, 1.0),
    (0.5, 1.0 - 1e-9, 1.0),
    (1.0 + 1e-12, 0.0, 1.0),
    (1.0 - 1e-12, 1e-8, 1e3),
    (0.9, 1e-8, 0.0),
]


def flow(xi, h, phi):
    """dphi/ds (2.7)."""
    a = mp.sqrt(1 + phi)
    # sqrt(1+phi) - xi = (1 - xi) + phi/(sqrt(1+phi) + 1): no rounding of a - 1 at tiny phi
    return h * a**3 - ((1 - xi) + phi / (a + 1)) * phi


def phi_s(xi, h):
    """The stationary root of (2.8a)."""
    if h == 0:
        return max(mp.mpf(0), xi * xi - 1)
    lo = max(mp.mpf(0), xi * xi - 1)  # F(lo) = h (1+lo)^(3/2) > 0
    hi = max(2 * lo, mp.mpf(1))
    while flow(xi, h, hi) > 0:
        hi *= 2
    for _ in range(200):  # bisection to ~60 bits, then Newton
        mid = (lo + hi) / 2
        if flow(xi, h, mid) > 0:
            lo = mid
        else:
            hi = mid
    x = (lo + hi) / 2
    for _ in range(100):
        dx = flow(xi, h, x) / mp.diff(lambda t: flow(xi, h, t), x)
        x -= dx
        if abs(dx) <= abs(x) * mp.mpf(10) ** (-mp.mp.dps + 5):
            break
    return x


def free_energy(xi, h, phi):
    """(2.12) with phi as an independent variable."""
    return (1 - h) * phi - mp.log(1 + phi) - 2 * xi * ((2 + phi) / mp.sqrt(1 + phi) - 2)


def inv_tau(xi, ps):
    """(2.26)."""
    return (mp.sqrt(1 + ps) - xi * (1 - ps / 2)) / (1 + ps)


class Branch:
    """phi(y) and ds/dy for one side of phi_s."""

    def __init__(self, xi, h, ps, phi0):
        self.xi, self.h, self.ps = xi, h, ps
        self.above = phi0 > ps
        if self.above:
            self.y0 = -mp.log(phi0 - ps)
        elif phi0 == 0:
            self.y0 = -mp.inf
        else:
            self.y0 = mp.log(phi0 / (ps - phi0))

    def delta(self, y):
        if self.above:
            return mp.exp(-y)
        return -self.ps / (1 + mp.exp(y))

    def phi(self, y):
        if self.above:
            return self.ps + mp.exp(-y)
        return self.ps / (1 + mp.exp(-y))

    def dps(self, y, extra):
        """Digits for F at y: the cancellation in F ~ |delta|/(1 + phi_s) plus 60 (+ extra)."""
        lost = -mp.log10(abs(self.delta(y)) / (1 + self.ps))
        return 60 + extra + max(0, int(lost))

    def integral(self, y1, y2, extra):
        """int_{y1}^{y2} ds/dy dy at the precision the far end needs."""
        with mp.workdps(self.dps(max(y1, y2), extra)):
            return +mp.quad(self.dsdy, [y1, y2])

    def dsdy(self, y):
        phi = self.phi(y)
        f = flow(self.xi, self.h, phi)
        if self.above:
            return -(phi - self.ps) / f
        return phi * (self.ps - phi) / (self.ps * f)


def trajectory(xi, h, phi0, extra, step, times=None):
    """(phi_s, 1/tau, times, rows) with rows = [(delta_phi, delta_free_energy)].

    `extra` digits are added to every working precision; `step` is the first y interval (the
    intervals double once |delta| < 1e-3 (1 + phi_s), up to 32 steps)."""
    with mp.workdps(DPS + extra):
        xi, h, phi0 = mp.mpf(xi), mp.mpf(h), mp.mpf(phi0)
        ps = phi_s(xi, h)
        with mp.workdps(DPS_PHI + extra):
            ps_hi = phi_s(xi, h)
            phi_min = free_energy(xi, h, ps_hi)

        def dfree(delta):
            with mp.workdps(DPS_PHI + extra):
                return free_energy(xi, h, ps_hi + delta) - phi_min

        if phi0 == ps or (h == 0 and phi0 == 0):
            # At rest (phi0 = phi_s), or the unstable fixed point phi = 0 of h = 0, xi > 1.
            times = times or [mp.mpf(0), mp.mpf(1), mp.mpf("1e15")]
            d = phi0 - ps
            return ps, inv_tau(xi, ps), times, [(d, dfree(d)) for _ in times]
        br = Branch(xi, h, ps, phi0)
        # Grid of y with cumulative s; a phi0 = 0 run starts its grid where phi ~ 1e-40 h.
        if br.y0 == -mp.inf:
            lam = max(abs(flow(xi, h, mp.mpf("1e-30")) - h) / mp.mpf("1e-30"), mp.mpf(1))
            ya = mp.log(mp.mpf("1e-40") * max(h, mp.mpf("1e-300")) / (lam * ps))
            nodes = [(ya, br.integral(-mp.inf, ya, extra))]
        else:
            nodes = [(br.y0, mp.mpf(0))]
        width = step
        while True:
            y, s = nodes[-1]
            if abs(br.delta(y)) < mp.mpf("1e-3") * (1 + ps):
                width = min(2 * width, 32 * step)
            y1 = y + width
            s1 = s + br.integral(y, y1, extra)
            nodes.append((y1, s1))
            if s1 > S_CAP or abs(dfree(br.delta(y1))) < FLOOR:
                break
        s_max = min(nodes[-1][1], S_CAP)
        if times is None:
            t0 = min(mp.mpf("1e-2"), s_max / 10**4)
            logs = [t0 * (s_max / t0) ** (mp.mpf(k) / 11) for k in range(12)]
            lins = [s_max * k / 10 for k in range(1, 11)]
            times = sorted({mp.mpf(float(t)) for t in [mp.mpf(0)] + logs + lins})
        rows = []
        for t in times:
            if t == 0:
                rows.append((phi0 - ps, dfree(phi0 - ps)))
                continue
            k = max((i for i, (_, s) in enumerate(nodes) if s <= t), default=None)
            if k is None:
                raise RuntimeError(f"time {t} before the first node: xi={xi} h={h} phi0={phi0}")
            yk, sk = nodes[k]
            y, sy = yk, sk
            for _ in range(60):
                dy = (t - sy) / br.dsdy(y)
                y += dy
                sy = sk + br.integral(yk, y, extra)
                if abs(dy) <= mp.mpf("1e-45"):
                    break
            else:
                raise RuntimeError(f"Newton did not converge: xi={xi} h={h} phi0={phi0} s={t}")
            d = br.delta(y)
            rows.append((d, dfree(d)))
        return ps, inv_tau(xi, ps), times, rows


def run(case):
    """The case at the table's precision, checked at 40 more digits on another y grid."""
    xi, h, phi0 = case
    ps, it, times, rows = trajectory(xi, h, phi0, 0, mp.mpf(1))
    ps2, it2, _, rows2 = trajectory(xi, h, phi0, 40, mp.mpf("0.7"), times)

    def rel(a, b):
        return mp.mpf(0) if a == b else abs((a - b) / b)

    errs = [rel(ps, ps2), rel(it, it2)]
    for (d, f), (d2, f2) in zip(rows, rows2):
        errs += [rel(d, d2), rel(f, f2)]
    e = max(errs)
    print(f"xi={xi!r} h={h!r} phi0={phi0!r}: {len(times)} times, s_max={mp.nstr(times[-1], 5)},"
          f" check {mp.nstr(e, 3)}", file=sys.stderr, flush=True)
    row = {
        "xi": xi, "h": h, "phi0": phi0,
        "phi_s": refcommon.s(ps), "inv_tau": refcommon.s(it),
        "points": [
            {"s": float(t), "delta_phi": refcommon.s(d), "delta_free_energy": refcommon.s(f)}
            for t, (d, f) in zip(times, rows)
        ],
    }
    return row, e


def main():
    with multiprocessing.Pool(2) as pool:
        results = pool.map(run, CASES)
    cases = [row for row, _ in results]
    worst = max(e for _, e in results)
    if worst > mp.mpf("1e-25"):
        raise SystemExit(f"self-check failed: {mp.nstr(worst, 3)}")
    refcommon.write_table(
        "relaxation",
        "Relaxation (2.7) from phi0 at exact double times s: delta_phi = phi(s) - phi_s and "
        "delta_free_energy = Phi(phi(s)) - Phi(phi_s) (2.12, 2.24b); also phi_s (2.8a) and 1/tau* "
        "(2.26). Exact implicit solution by quadrature; checked at 40 more digits on another grid "
        f"to {mp.nstr(worst, 2)} relative.",
        cases,
        DPS,
    )


if __name__ == "__main__":
    main()
