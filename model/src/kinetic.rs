//! Friction and noise of the impurity in a maximum-entropy (Maxwellian) fluid: the kinetic
//! theory of the paper's Sec. V and App. B.
//!
//! The values at φ = 0 fix the critical domain (Sec. V.C). For the maximum-entropy fluid
//! f*(v) = (3/2π)^{3/2} e^{−3v²/2} (A28), with ⟨v²⟩ = 1, the speed moments are
//! ⟨v⁻¹⟩ = (6/π)^{1/2}, ⟨v⟩ = (8/3π)^{1/2} and ⟨v³⟩ = (4/3)(8/3π)^{1/2}, so that exactly:

/// γ*′(0) = ⟨v⁻¹⟩⟨v²⟩/(5⟨v⟩) = 3/10 (Sec. V, below 3.4).
pub const GAMMA_PRIME_0: f64 = 0.3;

/// n1*(0) = 3⟨v³⟩/(4⟨v²⟩⟨v⟩) = 1 (Sec. V, below 3.4).
pub const N1_0: f64 = 1.0;

/// n2*(0) = 1 (Sec. V, below 3.4).
pub const N2_0: f64 = 1.0;

/// B(0) = 2n1*(0)/(3γ*′(0)) = 20/9 (3.15, 1.23).
pub const B_0: f64 = 20.0 / 9.0;
