"""Reference values for the maximum-entropy theory (paper Sec. II and IV): makes maxent.json.

For each exact double pair (xi, h) it solves the equation of state (2.10)
    h = phi [ (1+phi)^(1/2) - xi ] / (1+phi)^(3/2)
for the physical root (u = (1+phi)^(1/2) > max(1, xi)) as the cubic (1-h)u^3 - xi u^2 - u + xi = 0
with mpmath.polyroots, then evaluates phi_s, Phi (2.12), Sigma (2.13), chi (2.14), alpha_h (2.15),
C_h (2.16), 1/tau* (2.26), omega_D (4.8) and, at a few times s, D*(s) (4.6) and MSD(s) (4.11) by the
textbook formulas. Working precision 120 digits beats every cancellation in those formulas for
these inputs once the digits lost to subtraction are added: Sigma and Phi at phi_s ~ h lose
2 log10(1/h) digits, so each row is done at 120 + 2.2 log10(1/h) digits (780 at h = 1e-300). Self-check: every row is recomputed at twice the working precision and
the two must agree to 35 digits, else the script fails. The table is therefore correct to all
30 digits written.

Run: python3 assets/reference/maxent.py
"""
import itertools

import mpmath
from mpmath import mp, mpf, sqrt, log, expm1

from refcommon import s, write_table

XIS = [0.0, 0.1, 0.5, 0.9, 0.99, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 1.0 + 1e-6, 1.01, 1.1, 1.25,
       1.4142135623730951, 1.5, 2.0, 3.0, 10.0, 1e3, 1e6]
HS = [0.0, 1e-300, 1e-100, 1e-30, 1e-12, 1e-8, 1e-4, 1e-3, 1e-2, 0.1, 0.3, 0.5, 0.9, 0.99,
      1.0 - 1e-9,
      # Inputs that once exposed a bug (a converged initial guess taken for a failed step).
      2.612754564084009e-281, 3.5725259218486847e-6]
TIMES = [0.0, 1e-12, 1e-6, 1e-3, 1.0, 1e3, 1e6, 1e15]


def phi_s(xi, h):
    xi, h = mpf(xi), mpf(h)
    if h == 0:
        return mpf(0) if xi <= 1 else xi * xi - 1
    lo = max(mpf(1), xi)
    roots = mpmath.polyroots([1 - h, -xi, -1, xi], maxsteps=400, extraprec=4 * mp.prec)
    real = [mpmath.re(r) for r in roots if abs(mpmath.im(r)) < mpf(10) ** (-mp.dps // 2)]
    u = max(r for r in real if r > lo)
    # Polish on the equation of state itself (polyroots works on the expanded cubic).
    u = mpmath.findroot(lambda u: (u * u - 1) * (u - xi) - h * u ** 3, u)
    return u * u - 1


def row(xi, h):
    xi_m, h_m = mpf(xi), mpf(h)
    phi = phi_s(xi, h)
    u = sqrt(1 + phi)
    Phi = (1 - h_m) * phi - log(1 + phi) - 2 * xi_m * ((2 + phi) / u - 2)
    Sigma = -2 * ((2 + phi) / u - 2)
    stiff = u - xi_m * (1 - phi / 2)
    gap = u - xi_m
    critical = stiff == 0
    chi = mpmath.inf if critical else (1 + phi) ** mpf(2.5) / stiff
    alpha_h = None if critical else chi * phi / (1 + phi) ** mpf(1.5)
    C_h = mpf(0) if phi == 0 else (alpha_h ** 2 / chi)
    inv_tau = stiff / (1 + phi)
    omega = gap / 2 if h_m == 0 else h_m * (1 + phi) ** mpf(1.5) / (2 * phi)
    traj = []
    for t in TIMES:
        t_m = mpf(t)
        if omega == 0:
            ds, msd = t_m / 3, t_m * t_m
        else:
            ds = -expm1(-omega * t_m) / (3 * omega)
            msd = 2 / omega ** 2 * (omega * t_m + expm1(-omega * t_m))
        traj.append((t_m, ds, msd))
    return dict(phi=phi, free_energy=Phi, entropy=Sigma, susceptibility=chi,
                expansion_coefficient=alpha_h, heat_capacity=C_h, inv_tau=inv_tau,
                omega_d=omega, traj=traj)


def compute(xi, h, dps):
    with mp.workdps(dps):
        return row(xi, h)


def agree(a, b, digits):
    if a is None or b is None:
        return a is b
    if a == b:
        return True
    return abs(a - b) <= abs(b) * mpf(10) ** (-digits)


def main():
    cases = []
    for xi, h in itertools.product(XIS, HS):
        # Sigma and Phi at phi_s ~ h lose 2*log10(1/h) digits by subtraction: pay for them.
        dps = 120 if h == 0 else 120 + int(2.2 * max(0.0, -mpmath.log10(h)))
        lo, hi = compute(xi, h, dps), compute(xi, h, 2 * dps)
        for key in lo:
            if key == "traj":
                for a, b in zip(lo[key], hi[key]):
                    assert all(agree(x, y, 35) for x, y in zip(a, b)), (xi, h, key)
            else:
                assert agree(lo[key], hi[key], 35), (xi, h, key, lo[key], hi[key])
        r = hi
        cases.append({
            "xi": xi, "h": h,
            "phi_s": s(r["phi"]), "free_energy": s(r["free_energy"]), "entropy": s(r["entropy"]),
            "susceptibility": s(r["susceptibility"]),
            "expansion_coefficient": None if r["expansion_coefficient"] is None
            else s(r["expansion_coefficient"]),
            "heat_capacity": s(r["heat_capacity"]), "inv_tau": s(r["inv_tau"]),
            "omega_d": s(r["omega_d"]),
            "times": [t for t in TIMES],
            "diffusion_s": [s(d) for _, d, _ in r["traj"]],
            "msd": [s(m) for _, _, m in r["traj"]],
        })
    write_table("maxent", "phi_s, Phi, Sigma, chi, alpha_h, C_h, 1/tau*, omega_D, D*(s), MSD(s) of "
                "the maximum-entropy theory (2.8a-2.16, 2.26, 4.6-4.11)", cases, 120)


if __name__ == "__main__":
    main()
