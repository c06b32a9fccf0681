"""Reference values for the Monte Carlo validation (tests/monte_carlo.rs).

The Monte Carlo bath is the maximum-entropy (Maxwellian) fluid with <c^2> = 1, so the h -> 0
kinetic predictions it must approach are those of Sec. III with that fluid:

* normal phase (3.12): phi_s / h -> n1*(0)/(1 - xi*), with n1*(0) = 3<c^3>/(4<c^2><c>);
* critical point xi* = 1 (n7): phi_s / sqrt(h) -> sqrt(lambda1),
  lambda1 = 2 B(0) [Gamma(5/4)/Gamma(3/4)]^2, B(0) = 2 n1*(0) / (3 gamma*'(0));
* ordered phase (3.10): phi_s -> phi_0s, the root of gamma*(phi_0s) = xi*, with (a27)
  gamma*(phi) = 3/(4 sqrt(phi) <c>) * E_{c1}[ |c0 - c1| (c0_hat . (c0 - c1)) ],  |c0|^2 = phi.

gamma* is computed here independently of the closed forms (b6a): with g = c0 - c1 Gaussian about
c0 (variance 1/3 per component), the angular integral is done exactly,
  int_{-1}^{1} mu e^{k mu} dmu = 2 (k cosh k - sinh k)/k^2,  k = r |c0| / sigma^2,
leaving a radial integral done by mpmath.quad. The moments of the Maxwellian (n1*(0) = 1,
gamma*'(0) = 3/10, B(0) = 20/9) are checked numerically from that integral (gamma*(0) = 1 and the
slope at small phi), which validates the quadrature.

It also holds cos and sin of 2 pi k/256, k = 0..255, the azimuth table of the random unit
vectors (src/monte_carlo/bath.rs), from mpmath's cospi and sinpi (exact at multiples of pi/2).

Accuracy: every value is computed at dps = 50 and again at dps = 70; the script asserts that the
two agree to 1e-40 (relative, absolute for the azimuths), so all 30 written digits are correct.
"""
import mpmath as mp

import refcommon



def sigma2():
    """The per-component variance of the bath, 1/3 (<c^2> = 1), at the working precision."""
    return mp.mpf(1) / 3


def mean_speed():
    """<c> = sqrt(8 sigma^2 / pi) for the Maxwellian with <c^2> = 1."""
    return mp.sqrt(8 * sigma2() / mp.pi)


def gamma_star(phi):
    """gamma*(phi) of (a27) for the Maxwellian bath, by a radial quadrature."""
    x = mp.sqrt(phi)
    s2 = sigma2()

    def angular(k):
        # 2 (k cosh k - sinh k)/k^2 times e^{-k}, written without overflow or cancellation.
        if k < mp.mpf("1e-3"):
            # series: 2(k/3 + k^3/30 + k^5/840 + ...) e^{-k}
            return 2 * (k / 3 + k**3 / 30 + k**5 / 840 + k**7 / 45360 + k**9 / 3991680) * mp.exp(-k)
        return ((k - 1) + (k + 1) * mp.exp(-2 * k)) / k**2

    def integrand(r):
        k = r * x / s2
        # e^{-(r^2 + x^2)/(2 s2)} e^{k} = e^{-(r - x)^2/(2 s2)}
        return r**4 * mp.exp(-((r - x) ** 2) / (2 * s2)) * angular(k)

    pref = (2 * mp.pi * s2) ** mp.mpf(-1.5) * 2 * mp.pi
    moment = pref * mp.quad(integrand, [0, x, x + 2, x + 6, mp.inf])
    return 3 * moment / (4 * x * mean_speed())


def phi_0s(xi):
    """The root of gamma*(phi) = xi (3.10), xi > 1."""
    xi = mp.mpf(xi)
    return mp.findroot(lambda p: gamma_star(p) - xi, xi**2 - 1 + mp.mpf("0.5"))


def constants():
    n1 = mp.mpf(1)  # 3<c^3>/(4<c^2><c>) = 1 for the Maxwellian, checked below
    gp = mp.mpf(3) / 10
    b0 = 2 * n1 / (3 * gp)
    lam1 = 2 * b0 * (mp.gamma(mp.mpf(5) / 4) / mp.gamma(mp.mpf(3) / 4)) ** 2
    return n1, gp, b0, lam1


def table(dps):
    mp.mp.dps = dps
    n1, gp, b0, lam1 = constants()
    # Checks of the quadrature against the Maxwellian's moments: gamma*(0) = 1, gamma*'(0) = 3/10.
    eps = mp.mpf(10) ** (-dps // 3)
    g_eps = gamma_star(eps)
    assert abs(g_eps - 1 - gp * eps) < 10 * eps**2, (g_eps, eps)
    # n1*(0): 3 <c^3> / (4 <c^2> <c>) from the Maxwellian's moments.
    c3 = 8 * mp.sqrt(2) * sigma2() ** mp.mpf(1.5) / mp.sqrt(mp.pi)
    assert abs(3 * c3 / (4 * 1 * mean_speed()) - n1) < mp.mpf(10) ** (-dps + 5)
    rows = []
    for xi in (0.5,):
        rows.append(("phi_s_over_h", xi, n1 / (1 - mp.mpf(xi))))
    rows.append(("phi_s_over_sqrt_h", 1.0, mp.sqrt(lam1)))
    for xi in (1.5,):
        rows.append(("phi_0s", xi, phi_0s(xi)))
    rows.append(("mean_speed", None, mean_speed()))
    for k in range(256):
        rows.append(("azimuth_cos", k, mp.cospi(mp.mpf(k) / 128)))
        rows.append(("azimuth_sin", k, mp.sinpi(mp.mpf(k) / 128)))
    return rows


def main():
    lo = table(50)
    hi = table(70)
    cases = []
    for (q, xi, v), (_, _, w) in zip(lo, hi):
        mp.mp.dps = 70
        azimuth = q.startswith("azimuth")
        assert abs(v - w) <= mp.mpf("1e-40") * (1 if azimuth else abs(w)), (q, xi, v, w)
        case = {"quantity": q, "value": refcommon.s(w)}
        if xi is not None:
            case["k" if azimuth else "xi"] = xi
        cases.append(case)
    refcommon.write_table(
        "monte_carlo",
        "h -> 0 limits the Monte Carlo must approach (Maxwellian bath, <c^2> = 1): "
        "phi_s/h in the normal phase (3.12), phi_s/sqrt(h) at xi* = 1 (n7), phi_0s with "
        "gamma*(phi_0s) = xi* in the ordered phase (3.10); the bath's mean speed <c>; and "
        "cos, sin of 2 pi k/256 (the azimuths of the random unit vectors).",
        cases,
        50,
    )


if __name__ == "__main__":
    main()
