//! The figures' titles, the paper's captions (plain text) and the tour's explanations.

/// A figure's words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Text {
    pub(crate) title: &'static str,
    pub(crate) caption: &'static str,
    /// What the figure shows, in two or three sentences (the tour).
    pub(crate) explanation: &'static str,
}

/// Figs. 1 … 12 in order.
pub(crate) const TEXTS: [Text; 12] = [
    // Fig. 1
    Text {
        title: "Order parameter φ̄_s versus h",
        caption: "Ratio of mean square velocities, φ̄_s, as a function of the mass ratio \
                  parameter h for ξ* = 0.9, 1, and 1.1.",
        explanation: "Below ξ* = 1 the impurity's mean square velocity vanishes with the mass \
                      ratio, φ̄_s ≈ h/(1 − ξ*), as with elastic collisions. Above ξ* = 1 it \
                      stays finite as h → 0 (φ̄_s → ξ*² − 1): the ordered phase. At ξ* = 1, \
                      φ̄_s ≈ (2h)^½.",
    },
    // Fig. 2
    Text {
        title: "Graphical solution ξ* = ξ0*(φ̄_s)",
        caption: "Plot of ξ0*(φ̄), Eq. (2.6), for h = 10⁻² (dotted line), h = 10⁻³ (dashed \
                  line), and h = 0 (solid line). The intercepts of the curves with the \
                  horizontal lines ξ* = 0.9, 1, and 1.1 give the corresponding values of \
                  φ̄_s(ξ*, h) (circles).",
        explanation: "The impurity's cooling rate ξ0*(φ̄) must equal the fluid's, ξ*: each \
                      circle is a stationary state. At h > 0 every line meets its curve once. \
                      At h = 0 the curve is (1 + φ̄)^½, which starts at 1: a line above 1 meets \
                      it at φ̄ = ξ*² − 1 (ordered phase); a line below 1 never meets it, and \
                      φ̄_s = 0 (normal phase).",
    },
    // Fig. 3
    Text {
        title: "φ̄_s and ε0/ε versus h at fixed α",
        caption: "Ratio of mean square velocities, φ̄_s, and of mean kinetic energies, ε0/ε, \
                  as functions of the mass ratio parameter h for α = 1, 0.95, and 0.99. \
                  [Sec. II: α0 = 1, σ = σ0, g = g0 = 1; the dotted lines for α = 1 are \
                  equipartition.]",
        explanation: "At a fixed restitution α < 1 the control parameter ξ* grows as 1/h, so a \
                      light enough mass ratio always reaches the ordered phase: φ̄_s ~ h⁻² and \
                      ε0/ε ~ h⁻³, a sharp break from equipartition (α = 1: φ̄_s = h/(1 − h), \
                      ε0/ε = 1).",
    },
    // Fig. 4
    Text {
        title: "Entropy Σ versus ξ*",
        caption: "Entropy as a function of ξ* for h = 10⁻² (dotted line), h = 10⁻³ (dashed \
                  line), and h = 0 (solid line).",
        explanation: "Σ = ∂Φ/∂ξ* is zero in the normal phase at h = 0 and negative in the \
                      ordered phase, −2(ξ* − 1)²/ξ*: a measure of the order. A field h > 0 \
                      rounds the transition.",
    },
    // Fig. 5
    Text {
        title: "Response functions 1/χ, α_h, C_h versus ξ*",
        caption: "Inverse susceptibility (χ⁻¹), expansion coefficient (α_h), and heat \
                  capacity (C_h) as functions of ξ* for h = 10⁻² (dotted line), h = 10⁻³ \
                  (dashed line), and h = 0 (solid line).",
        explanation: "At h = 0 the susceptibility diverges at ξ* = 1 (1/χ → 0), α_h jumps from \
                      0 to 2 and C_h is continuous: a second-order transition with exponents \
                      γ̂ = 1, α̂ = −1. A field smooths all three.",
    },
    // Fig. 6
    Text {
        title: "Variational free energy Φ(ξ*, 0; φ̄)",
        caption: "Variational free energy Φ(ξ*, h = 0; φ̄) for ξ* = 0.9, 1, and 1.1.",
        explanation: "A Landau free energy: its minimum is the stationary state. For ξ* ≤ 1 it \
                      sits at φ̄ = 0; for ξ* > 1 it moves to φ̄ = ξ*² − 1 and Φ there is \
                      negative. The dynamics (2.24) runs downhill in Φ.",
    },
    // Fig. 7
    Text {
        title: "Inverse relaxation time 1/τ* versus h",
        caption: "Inverse characteristic time τ*⁻¹ as a function of the mass ratio parameter \
                  h for ξ* = 0.9, 1, and 1.1.",
        explanation: "The rate of approach to the stationary state stays finite as h → 0 away \
                      from ξ* = 1, but vanishes at ξ* = 1 as h^½: critical slowing down, since \
                      τ* ∝ χ.",
    },
    // Fig. 8
    Text {
        title: "Friction γ*(φ) and noise n1*(φ), n2*(φ)",
        caption: "Plot of the friction coefficient γ*(φ) (solid line) and the noise functions \
         n1*(φ) (dashed line) and n2*(φ) (dotted line).",
        explanation: "The impurity's friction grows with its energy φ (γ*(0) = 1, γ*′(0) = 3/10): a hotter \
         impurity collides more often. That is what lets it keep up with a fast-cooling fluid \
         in the ordered phase.",
    },
    // Fig. 9
    Text {
        title: "Deterministic limit φ̄_0s(ξ*)",
        caption: "Plot of the order parameter in the deterministic limit, φ̄_0s, as a function of ξ*. \
         The dashed line is the maximum entropy estimate φ̄_s = ξ*² − 1 of Sec. II.",
        explanation: "With the noise switched off (h = 0) the kinetic theory has φ̄_0s = 0 up to ξ* = 1 and \
         the root of γ*(φ) = ξ* above: the same two phases as the phenomenological theory, \
         with a different slope (1/γ*′(0) = 10/3 instead of 2).",
    },
    // Fig. 10
    Text {
        title: "The function B(φ)",
        caption: "Plot of the function B(φ) defined in Eq. (3.15).",
        explanation: "B sets the width of the ordered phase's Gaussian distribution of φ, Δφ_s = (B h)^½ \
         (3.14); B(0) = 20/9 ≈ 2.22 sets it in the critical domain.",
    },
    // Fig. 11
    Text {
        title: "Critical scaling η̄_s(δ) and Δη_s(δ)",
        caption: "Plot of η̄_s(δ) (solid line) and Δη_s (dotted line). The dashed line represents the \
         phenomenological approximation η̄_s(δ) → δ + (δ² + 2)^½, Eq. (2.9b).",
        explanation: "Near the critical point φ̄_s = h^½ η̄_s(δ) with δ = (ξ* − 1)/h^½: one curve for every \
         small h. η̄_s goes from n1*(0)/|δ| (normal) through λ1^½ ≈ 1.56 to δ/γ*′(0) \
         (ordered); the relative width Δη_s/η̄_s falls from (2/3)^½ to 0.",
    },
    // Fig. 12
    Text {
        title: "Stationary distribution P*_s(x)",
        caption: "Plot of the normalized distribution function P*_s(x) for δ ≡ (ξ* − 1)/h^½ = −∞ \
         (···), −1 (–··–), 0 (–·–), 2 (– –), and 5 (—).",
        explanation: "The shape of the impurity's energy distribution about its mean (x = φ/φ̄_s): \
         Maxwell–Boltzmann in the normal phase (δ = −∞), a sharp Gaussian about x = 1 deep \
         in the ordered phase; the crossover is continuous.",
    },
];
