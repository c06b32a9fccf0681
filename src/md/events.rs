//! The two-body events of hard spheres: when a pair meets, and what the collision does.
//!
//! # Collision time
//! Two spheres at separation r = r_i − r_j with relative velocity v = v_i − v_j touch when
//! |r + v t| = d (d the contact distance), the smaller root of v² t² + 2 b t + (r² − d²) = 0,
//! b = r·v. In the numerically stable form (no cancellation between −b and √D),
//!
//! ```text
//! t = (r² − d²) / (−b + √D),   D = b² − v² (r² − d²),
//! ```
//!
//! for an approaching pair (b < 0) with D ≥ 0. Round-off can leave a pair that just collided
//! slightly overlapping (r² < d²). Following Bannerman, Strobl, Santos, Lue & Lue,
//! "Stable algorithm for event detection in event-driven particle dynamics" (Comput. Part.
//! Mech. 1, 191 (2014)), an overlapping pair collides at once (t = 0) if it approaches and is
//! ignored if it recedes: the collision then always pushes it apart, so it can neither stall
//! (repeated zero-time events) nor pass through (a missed root).
//!
//! # Collision rule
//! Smooth inelastic spheres with normal restitution α: with n̂ = r/|r| and g_n = v·n̂ < 0,
//!
//! ```text
//! v_i′ = v_i − (1 + α) m_j/(m_i + m_j) g_n n̂,   v_j′ = v_j + (1 + α) m_i/(m_i + m_j) g_n n̂,
//! ```
//!
//! which conserves momentum and changes the kinetic energy by −(1 − α²) μ g_n²/2, μ = m_i m_j/(m_i
//! + m_j) (the rule of (a8)–(a9) of the paper for the impurity, and of the fluid for α).

/// Vector difference a − b.
#[inline(always)]
pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Dot product.
#[inline(always)]
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Time from now until the pair at separation `r` with relative velocity `v` touches at contact
/// distance squared `d2`, or +∞ if it never does (module docs: 0 for an approaching overlapping
/// pair, +∞ for a receding one; +∞ for `d2` = −∞, a pair that cannot touch).
#[inline(always)]
pub(crate) fn contact_time(r: [f64; 3], v: [f64; 3], d2: f64) -> f64 {
    let b = dot(r, v);
    if b >= 0.0 {
        return f64::INFINITY;
    }
    let c = dot(r, r) - d2;
    if c <= 0.0 {
        return 0.0;
    }
    let v2 = dot(v, v);
    let disc = b * b - v2 * c;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    c / (disc.sqrt() - b)
}

/// The velocity changes of a colliding pair (module docs): returns (Δv_i, Δv_j) and the kinetic
/// energy change (≤ 0), for separation `r` at contact, relative velocity `v`, restitution
/// `alpha` and masses `mi`, `mj`.
#[inline(always)]
pub(crate) fn collide(
    r: [f64; 3],
    v: [f64; 3],
    alpha: f64,
    mi: f64,
    mj: f64,
) -> ([f64; 3], [f64; 3], f64) {
    let r2 = dot(r, r);
    // g_n |r| = v·r; the impulse along r̂ is (1+α)μ g_n, written with r/|r|² to need no sqrt.
    let b = dot(r, v);
    let m = mi + mj;
    let k = (1.0 + alpha) * b / r2;
    let ki = -k * mj / m;
    let kj = k * mi / m;
    let gn2 = b * b / r2;
    let de = -0.5 * (1.0 - alpha * alpha) * (mi * mj / m) * gn2;
    (
        [ki * r[0], ki * r[1], ki * r[2]],
        [kj * r[0], kj * r[1], kj * r[2]],
        de,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn head_on_pair_meets_at_the_gap_over_the_speed() {
        // Centres 3 apart, closing at speed 2, contact at 1: they meet after (3 − 1)/2 = 1.
        let t = contact_time([3.0, 0.0, 0.0], [-2.0, 0.0, 0.0], 1.0);
        assert!((t - 1.0).abs() < 1e-15, "{t}");
        assert_eq!(
            contact_time([3.0, 0.0, 0.0], [2.0, 0.0, 0.0], 1.0),
            f64::INFINITY
        );
        // Passing at impact parameter 2 > 1: no contact.
        assert_eq!(
            contact_time([3.0, 2.0, 0.0], [-1.0, 0.0, 0.0], 1.0),
            f64::INFINITY
        );
    }

    #[test]
    fn an_overlapping_pair_collides_now_if_approaching_and_never_if_receding() {
        let r = [0.999_999_999, 0.0, 0.0];
        assert_eq!(contact_time(r, [-1.0, 0.0, 0.0], 1.0), 0.0);
        assert_eq!(contact_time(r, [1.0, 0.0, 0.0], 1.0), f64::INFINITY);
    }

    #[test]
    fn the_rule_conserves_momentum_and_loses_the_stated_energy() {
        let r = [0.6, 0.8, 0.0];
        let vi = [-1.0, 0.3, 0.2];
        let vj = [0.5, -0.7, 0.1];
        let (mi, mj, alpha) = (1.0, 7.0, 0.8);
        let v = sub(vi, vj);
        let (di, dj, de) = collide(r, v, alpha, mi, mj);
        let e = |v: [f64; 3], m: f64| 0.5 * m * dot(v, v);
        let vi2 = [vi[0] + di[0], vi[1] + di[1], vi[2] + di[2]];
        let vj2 = [vj[0] + dj[0], vj[1] + dj[1], vj[2] + dj[2]];
        for a in 0..3 {
            assert!((mi * di[a] + mj * dj[a]).abs() < 1e-15);
        }
        let lost = e(vi2, mi) + e(vj2, mj) - e(vi, mi) - e(vj, mj);
        assert!((lost - de).abs() < 1e-14, "{lost} {de}");
        // The normal relative velocity is reversed and scaled by α.
        let gn = |v: [f64; 3]| dot(v, r);
        assert!((gn(sub(vi2, vj2)) + alpha * gn(v)).abs() < 1e-14);
    }
}
