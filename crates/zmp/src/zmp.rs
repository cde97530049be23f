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
    if den.is_nan() {
        return Err(ZmpError::NonFinite {
            what: "vertical ground reaction",
        });
    }
    if den <= 0.0 {
        return Err(ZmpError::NoVerticalLoad {
            vertical_force: den,
        });
    }
    let x = num / den;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ZmpError::NonFinite { what: "zmp_x" })
    }
}
