//! The spectrum of the discrete operator, by bisection on a cancellation-free Sturm count.
//!
//! The semi-discrete equation is dm/ds = L m with L the generator of a birth–death chain
//! (rates r⁺_j up, r⁻_{j+1} down). Detailed balance makes L similar to −S with S symmetric,
//! positive semidefinite and tridiagonal: S = Π^{−½}(−L)Π^{½} = GᵀG, where G is the
//! (N − 1) × N bidiagonal "gradient" with G_{k,k} = −√r⁺_k, G_{k,k+1} = √r⁻_{k+1}. The nonzero
//! eigenvalues of S are those of the (N − 1) × (N − 1) tridiagonal GGᵀ (diagonal r⁺_k + r⁻_{k+1},
//! off-diagonal −√(r⁺_{k+1} r⁻_{k+1})), which has no zero mode: its smallest eigenvalue is the
//! relaxation rate λ1.
//!
//! The number of eigenvalues of GGᵀ below σ is the number of negative pivots q_k of
//! GGᵀ − σI = LDLᵀ, computed in the differential stationary qd form (Dhillon & Parlett, "Orthogonal
//! eigenvectors and relative gaps", SIAM J. Matrix Anal. Appl. 25 (2004), the dstqds transform):
//!   s_0 = r⁺_0 − σ,  q_k = r⁻_{k+1} + s_k,  s_{k+1} = r⁺_{k+1} s_k/q_k − σ,
//! in which the only subtraction is that of the shift. The rates span many decades (the diffusion
//! in x, D/φ², grows like h/φ toward φ → 0), and a plain Sturm count on S would then only locate
//! λ1 to ~ε·‖S‖; the factored form keeps high relative accuracy for the small eigenvalues
//! (measured: the five lowest agree with nalgebra's dense `SymmetricEigen` on S to ≤ 9e−14
//! relative at N = 120 in the three regimes, test `bisection_matches_dense_eigensolver`).
//!
//! Written by hand: nalgebra's `SymmetricEigen` is dense, O(N³) for N in the thousands (seconds
//! where bisection takes milliseconds), and guarantees only ~ε‖S‖ absolute.

/// The number of eigenvalues of GGᵀ below σ (see the module docs).
fn count_below(up: &[f64], down: &[f64], sigma: f64) -> usize {
    let mut count = 0;
    let mut s = up[0] - sigma;
    for k in 0..up.len() {
        let mut q = down[k] + s;
        if q == 0.0 {
            // A zero pivot: perturb it by one relative ulp of its terms.
            q = -f64::EPSILON * (down[k] + s.abs()).max(f64::MIN_POSITIVE);
        }
        if q < 0.0 {
            count += 1;
        }
        if k + 1 < up.len() {
            s = up[k + 1] * (s / q) - sigma;
        }
    }
    count
}

/// The k-th smallest eigenvalue (k = 1, 2, …) of GGᵀ, i.e. λ_k of −L, to a few ulp relative.
///
/// Bisection: from the Gershgorin bound, halve until the count drops below k, then bisect the
/// remaining factor-2 bracket to full precision (~ log2 of the bound's ratio to λ_k plus 53
/// counts of O(N) each). `None` if k is 0 or exceeds N − 1.
pub(super) fn eigenvalue(up: &[f64], down: &[f64], k: usize) -> Option<f64> {
    if k == 0 || k > up.len() {
        return None;
    }
    let max = up.iter().chain(down).copied().fold(0.0_f64, f64::max);
    let mut hi = 4.0 * max;
    while hi > f64::MIN_POSITIVE && count_below(up, down, 0.5 * hi) >= k {
        hi *= 0.5;
    }
    let mut lo = 0.5 * hi;
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if count_below(up, down, mid) >= k {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}
