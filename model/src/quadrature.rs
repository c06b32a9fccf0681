//! Gauss–Legendre quadrature, shared by every module that integrates a smooth function.
//!
//! Nodes are the zeros of the Legendre polynomial P_n, found by Newton's method from the
//! Tricomi initial guesses; weights w_i = 2/((1 − x_i²) P_n′(x_i)²) (DLMF 3.5.19–3.5.20).
//! The n-point rule integrates polynomials of degree 2n − 1 exactly; for a function analytic
//! inside the Bernstein ellipse with foci ±1 and semi-axis sum ρ the error falls as ρ^(−2n).
//! Nodes and weights are accurate to a few ulp for n ≤ 200.
//!
//! Written by hand: the rule is twenty lines, and the quadrature crates either pull in
//! dependencies the model crate must not have or do not give the nodes themselves.

/// An n-point Gauss–Legendre rule on [−1, 1].
#[derive(Debug, Clone)]
pub struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// The n-point rule, n ≥ 1.
    ///
    /// # Panics
    /// If `n == 0`.
    pub fn new(n: usize) -> Self {
        assert!(n > 0, "a Gauss–Legendre rule needs at least one node");
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            // Tricomi: x ≈ (1 − (n−1)/(8n³)) cos(π(4i + 3)/(4n + 2)), largest first.
            let mut x = (1.0 - (nf - 1.0) / (8.0 * nf * nf * nf))
                * (std::f64::consts::PI * (4 * i + 3) as f64 / (4.0 * nf + 2.0)).cos();
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 1e-17 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            let w = 2.0 / ((1.0 - x * x) * d * d);
            nodes[i] = -x;
            nodes[n - 1 - i] = x;
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        if n % 2 == 1 {
            nodes[n / 2] = 0.0;
        }
        Self { nodes, weights }
    }

    /// ∫_a^b f(x) dx by the rule mapped onto [a, b].
    pub fn integrate(&self, a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
        let mid = 0.5 * (a + b);
        let half = 0.5 * (b - a);
        let sum: f64 = self
            .nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(mid + half * x))
            .sum();
        half * sum
    }

    /// The nodes on [−1, 1], increasing.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The weights, matching [`Self::nodes`].
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
}

/// (P_n(x), P_n′(x)) by the three-term recurrence (DLMF 18.9.1) and DLMF 18.9.20.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let p = if n == 0 { 1.0 } else { p1 };
    (p, n as f64 * (x * p - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_of_degree_2n_minus_1_exactly() {
        for n in [1, 2, 5, 16, 41] {
            let rule = GaussLegendre::new(n);
            let degree = 2 * n - 1;
            // ∫_0^1 x^d dx = 1/(d + 1)
            let got = rule.integrate(0.0, 1.0, |x| x.powi(degree as i32));
            let want = 1.0 / (degree as f64 + 1.0);
            // A node off by one ulp moves x^d by d ulp: the tolerance scales with the degree.
            let tol = 4.0 * (degree as f64 + 1.0) * f64::EPSILON;
            assert!((got - want).abs() <= tol * want, "n={n}: {got} vs {want}");
            let total: f64 = rule.weights().iter().sum();
            assert!((total - 2.0).abs() <= 4.0 * n as f64 * f64::EPSILON);
        }
    }

    #[test]
    fn converges_geometrically_for_analytic_functions() {
        // ∫_0^1 e^x dx = e − 1 to rounding with 12 nodes.
        let got = GaussLegendre::new(12).integrate(0.0, 1.0, f64::exp);
        assert!((got - (std::f64::consts::E - 1.0)).abs() <= 4.0 * f64::EPSILON);
    }
}
