//! The immutable multibody `Model` built from a `walkspec_model::Biped`.
//!
//! Seven bodies with mass, in the project's link order
//! `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L, foot_L]`; body `i` is moved by the
//! generalized velocity `i + 2` (the trunk by the base pitch; the two prismatic base joints
//! carry massless links and are folded into the trunk's three-degree-of-freedom base joint).

use walkspec_model::Biped;

/// Number of bodies with mass.
pub(crate) const NB: usize = 7;

/// Parent of each body (`usize::MAX` for the trunk, whose parent is the world via the base).
pub(crate) const PARENT: [usize; NB] = [usize::MAX, 0, 1, 2, 0, 4, 5];

/// The immutable description of the planar floating-base biped used by the algorithms.
///
/// Built once from a [`Biped`] with [`Model::new`]; pair it with a [`crate::Data`] workspace
/// made by [`crate::Data::new`]. Bodies are `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L,
/// foot_L]`, generalized coordinates
/// `q = [x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) gravity: f64,
    pub(crate) mass: [f64; NB],
    pub(crate) com: [[f64; 2]; NB],
    pub(crate) inertia: [f64; NB],
    pub(crate) thigh_length: f64,
    pub(crate) shin_length: f64,
    pub(crate) heel: [f64; 2],
    pub(crate) toe: [f64; 2],
    pub(crate) total_mass: f64,
}

impl Model {
    /// Number of generalized coordinates.
    pub const NQ: usize = walkspec_model::NQ;
    /// Number of generalized velocities (equal to [`Model::NQ`]: the base pitch is an angle).
    pub const NV: usize = walkspec_model::NV;
    /// Number of bodies with mass: trunk, two thighs, two shins, two feet.
    pub const NBODIES: usize = NB;
    /// Number of contact points: `[heel_R, toe_R, heel_L, toe_L]`.
    pub const NCONTACTS: usize = 4;

    /// Builds the model from a robot description (lengths [m], masses [kg], inertias
    /// [kg m^2], gravity [m/s^2]). The description is taken as is; validate it with
    /// [`Biped::validate`] first if it comes from a user.
    pub fn new(biped: &Biped) -> Model {
        let tr = &biped.trunk;
        let th = &biped.thigh;
        let sh = &biped.shin;
        let ft = &biped.foot;
        let mass = [
            tr.mass, th.mass, sh.mass, ft.mass, th.mass, sh.mass, ft.mass,
        ];
        let com = [tr.com, th.com, sh.com, ft.com, th.com, sh.com, ft.com];
        let inertia = [
            tr.inertia, th.inertia, sh.inertia, ft.inertia, th.inertia, sh.inertia, ft.inertia,
        ];
        Model {
            gravity: biped.gravity,
            mass,
            com,
            inertia,
            thigh_length: th.length,
            shin_length: sh.length,
            heel: biped.heel_point(),
            toe: biped.toe_point(),
            total_mass: mass.iter().sum(),
        }
    }

    /// [m/s^2] Magnitude of gravity, acting along world -z.
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// [kg] Total mass of the seven bodies.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }
}
