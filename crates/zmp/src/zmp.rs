//! The multi-body ZMP of a planar motion (Appendix B).
//!
//! Moment balance about the y axis at the ground point `P = (p, h)`: for each link, the
//! rate of change of its angular momentum about `P` is `(r_i - P) x m_i a_i + I_i w_i`
//! (y component, `(r x F)_y = r_z F_x - r_x F_z`), and the external moments about `P` are
//! gravity's `(x_i - p) m_i g` plus zero from the ground reaction acting at its ZMP. So
//! `sum [ m_i (z_i - h) xdd_i - m_i (x_i - p) zdd_i + I_i w_i ] = sum m_i g (x_i - p)`, i.e.
//!
//! `p = [sum m_i (zdd_i + g) x_i - sum m_i xdd_i (z_i - h) - sum I_i w_i] / sum m_i (zdd_i + g)`.
//!
//! The inertia term carries a minus sign because pitch is a rotation about +y (positive
//! turning +z toward +x): a link spinning up forward (`w_i > 0`) needs a moment `+I_i w_i`
//! about +y, which the ground supplies by moving its reaction backward.

use walkspec_model::{Biped, LinkState, NLINKS, NQ, link_states};

use crate::ZmpError;

/// [kg] Link masses in the link order `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L, foot_L]`.
pub fn link_masses(biped: &Biped) -> [f64; NLINKS] {
    biped.link_masses()
}

/// [kg m^2] Link pitch inertias about their centres of mass, in link order.
fn link_inertias(biped: &Biped) -> [f64; NLINKS] {
    biped.link_inertias()
}

/// [m] World x of the ZMP of the motion `(q, v, a)` on level ground at height
/// `ground_height` [m].
///
/// `q` [m, m, rad, rad...], `v` and `a` its first and second time derivatives, in the order
/// `[x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`. Uses every link's
/// mass, centre-of-mass acceleration, pitch inertia and pitch acceleration (see the module
/// documentation for the formula and the sign of the inertia term). No allocation.
///
/// Errors: [`ZmpError::NoVerticalLoad`] when `sum m_i (zdd_i + g) <= 0` [N];
/// [`ZmpError::NonFinite`] for a non-finite ground height or result.
pub fn zmp_x(
    biped: &Biped,
    q: &[f64; NQ],
    v: &[f64; NQ],
    a: &[f64; NQ],
    ground_height: f64,
) -> Result<f64, ZmpError> {
    let states = link_states(biped, q, v, a);
    zmp_x_from_states(biped, &states, ground_height)
}

/// [m] World x of the ZMP from precomputed link states (as [`zmp_x`], which calls
/// `walkspec_model::link_states` and then this).
///
/// `states`: world-frame link states in link order; `ground_height` [m].
pub fn zmp_x_from_states(
    biped: &Biped,
    states: &[LinkState; NLINKS],
    ground_height: f64,
) -> Result<f64, ZmpError> {
    if !ground_height.is_finite() {
        return Err(ZmpError::NonFinite {
            what: "ground_height",
        });
    }
    let masses = link_masses(biped);
    let inertias = link_inertias(biped);
    let g = biped.gravity;
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..NLINKS {
        let s = &states[i];
        let m = masses[i];
        let fz = m * (s.com_acc[1] + g);
        den += fz;
        num += fz * s.com[0]
            - m * s.com_acc[0] * (s.com[1] - ground_height)
            - inertias[i] * s.pitch_acc;
    }
    zmp_from_sums(num, den)
}

/// [m] The level-ground ZMP `x = num / den` from its two sums: `num` [N m] the moment sum
/// `sum m_i (zdd_i + g) x_i - m_i xdd_i (z_i - h) - I_i phidd_i` and `den` [N] the vertical
/// ground reaction `sum m_i (zdd_i + g)` ([`zmp_x_from_states`]'s formula, for callers that
/// sum the links their own way).
///
/// Errors: [`ZmpError::NoVerticalLoad`] when `den <= 0` N; [`ZmpError::NonFinite`] for a NaN
/// `den` or a non-finite result.
#[inline]
pub fn zmp_from_sums(num: f64, den: f64) -> Result<f64, ZmpError> {
    pressing(den, "vertical ground reaction")?;
    let x = num / den;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ZmpError::NonFinite { what: "zmp_x" })
    }
}

/// Whether the ground reaction `force` [N] (vertical, or normal to a support line, named
/// `what`) presses into the ground.
#[inline]
fn pressing(force: f64, what: &'static str) -> Result<(), ZmpError> {
    if force.is_nan() {
        return Err(ZmpError::NonFinite { what });
    }
    if force <= 0.0 {
        return Err(ZmpError::NoVerticalLoad {
            vertical_force: force,
        });
    }
    Ok(())
}

/// [m] World point `(x, z)` of the ZMP on an inclined support line: where the line of
/// action of the ground reaction the motion needs crosses the line through `point` [m] with
/// unit direction `direction` [-] (forward along the ground, `(cos a, sin a)` for a slope
/// `a` rising forward).
///
/// The reaction is `F = sum m_i (a_i - g)` [N] and its moment about `P = point` is
/// `M_P = sum [(r_i - P) x m_i (a_i - g)]_y + sum I_i w_i` [N m]; the reaction applied at
/// `C = P + s u` has no moment there when `s (u x F)_y = M_P`, i.e.
/// `s = -M_P / (F . n)` with the normal `n = (-u_z, u_x)`. On level ground (`u = (1, 0)`,
/// `P = (0, h)`) this is [`zmp_x_from_states`]'s formula. No allocation.
///
/// Errors: [`ZmpError::NoVerticalLoad`] (with the normal force `F . n`) when the reaction
/// does not press into the line (`F . n <= 0` N); [`ZmpError::NonFinite`] for a non-finite
/// input or result.
pub fn zmp_on_line_from_states(
    biped: &Biped,
    states: &[LinkState; NLINKS],
    point: [f64; 2],
    direction: [f64; 2],
) -> Result<[f64; 2], ZmpError> {
    if !(point.iter().chain(direction.iter()).all(|v| v.is_finite())) {
        return Err(ZmpError::NonFinite {
            what: "support line",
        });
    }
    let masses = link_masses(biped);
    let inertias = link_inertias(biped);
    let g = biped.gravity;
    let (mut fx, mut fz, mut moment) = (0.0, 0.0, 0.0);
    for i in 0..NLINKS {
        let s = &states[i];
        let m = masses[i];
        let (gx, gz) = (m * s.com_acc[0], m * (s.com_acc[1] + g));
        fx += gx;
        fz += gz;
        let (rx, rz) = (s.com[0] - point[0], s.com[1] - point[1]);
        moment += rz * gx - rx * gz + inertias[i] * s.pitch_acc;
    }
    let normal_force = -direction[1] * fx + direction[0] * fz;
    pressing(normal_force, "normal ground reaction")?;
    let s = -moment / normal_force;
    let c = [point[0] + s * direction[0], point[1] + s * direction[1]];
    if c[0].is_finite() && c[1].is_finite() {
        Ok(c)
    } else {
        Err(ZmpError::NonFinite { what: "zmp" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use walkspec_model::center_of_mass;

    /// A walking-like pose with made-up rates and accelerations.
    fn moving() -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
        let q = [0.1, 0.82, 0.05, -0.3, 0.5, -0.2, 0.2, 0.3, -0.4];
        let v = [0.6, 0.05, 0.1, 1.0, -2.0, 0.5, -1.0, 1.5, 0.3];
        let a = [1.5, -0.8, 0.4, 3.0, -6.0, 2.0, -4.0, 5.0, 1.0];
        (q, v, a)
    }

    #[test]
    fn on_a_level_line_it_is_the_level_zmp() {
        let b = Biped::huang1999();
        let (q, v, a) = moving();
        let states = link_states(&b, &q, &v, &a);
        for h in [0.0, 0.07, -0.2] {
            let x = zmp_x_from_states(&b, &states, h).unwrap();
            // Any point of the line, either direction along it.
            for (p, u) in [
                ([0.0, h], [1.0, 0.0]),
                ([0.7, h], [1.0, 0.0]),
                ([-0.3, h], [1.0, 0.0]),
            ] {
                let c = zmp_on_line_from_states(&b, &states, p, u).unwrap();
                assert!((c[0] - x).abs() < 1e-12, "{} vs {x}", c[0]);
                assert!((c[1] - h).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn at_rest_on_a_slope_it_is_under_the_centre_of_mass() {
        let b = Biped::huang1999();
        let q = [0.2, 0.85, 0.0, 0.1, 0.2, -0.3, -0.1, 0.3, -0.2];
        let zero = [0.0; NQ];
        let states = link_states(&b, &q, &zero, &zero);
        let com = center_of_mass(&b, &q);
        let a = 10f64.to_radians();
        let u = [a.cos(), a.sin()];
        let c = zmp_on_line_from_states(&b, &states, [0.0, 0.0], u).unwrap();
        assert!((c[0] - com[0]).abs() < 1e-12);
        assert!((c[1] - com[0] * a.tan()).abs() < 1e-12);
    }

    #[test]
    fn the_reaction_is_balanced_at_the_zmp_on_a_slope() {
        // The moment of the needed reaction about the returned point is zero, and the point
        // is on the line.
        let b = Biped::huang1999();
        let (q, v, a) = moving();
        let states = link_states(&b, &q, &v, &a);
        let ang = -0.2_f64;
        let (p, u) = ([0.3, 0.05], [ang.cos(), ang.sin()]);
        let c = zmp_on_line_from_states(&b, &states, p, u).unwrap();
        let cross = (c[0] - p[0]) * u[1] - (c[1] - p[1]) * u[0];
        assert!(cross.abs() < 1e-14);
        let masses = link_masses(&b);
        let inertias = link_inertias(&b);
        let mut m = 0.0;
        for i in 0..NLINKS {
            let s = &states[i];
            let (gx, gz) = (
                masses[i] * s.com_acc[0],
                masses[i] * (s.com_acc[1] + b.gravity),
            );
            m += (s.com[1] - c[1]) * gx - (s.com[0] - c[0]) * gz + inertias[i] * s.pitch_acc;
        }
        assert!(m.abs() < 1e-10, "moment {m} N m");
        // A reaction pulling away from a line gives no ZMP.
        let up = [0.0, 1.0];
        assert!(matches!(
            zmp_on_line_from_states(&b, &states, p, up),
            Err(ZmpError::NoVerticalLoad { .. })
        ));
    }
}
