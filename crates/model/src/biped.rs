//! The robot description: link lengths, masses, inertias, centres of mass, foot geometry.

use serde::{Deserialize, Serialize};

use crate::ModelError;

/// One rigid link of a leg or the trunk, described in its own frame.
///
/// The link frame has its origin at the link's proximal joint (the hip point for the trunk,
/// the hip for the thigh, the knee for the shin) and, in the zero pose, its axes aligned
/// with the world's: x forward, z up. The distal joint of a leg link lies at `(0, -length)`;
/// the trunk extends upward from the hip point to `(0, +length)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// [m] Length from the proximal to the distal joint (trunk: hip point to the top).
    pub length: f64,
    /// [kg] Mass.
    pub mass: f64,
    /// [kg m^2] Pitch moment of inertia (about the y axis) through the centre of mass.
    pub inertia: f64,
    /// [m] Centre of mass `(x, z)` in the link frame (RON: a tuple `(x, z)`, not `[x, z]`).
    pub com: [f64; 2],
}

/// The foot, in its own frame: origin at the ankle joint, x forward and z up when flat.
///
/// The sole is the segment from the heel point `(-heel_length, -ankle_height)` to the toe
/// point `(toe_length, -ankle_height)`; heel and toe are the contact points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Foot {
    /// [kg] Mass.
    pub mass: f64,
    /// [kg m^2] Pitch moment of inertia through the centre of mass.
    pub inertia: f64,
    /// [m] Centre of mass `(x, z)` relative to the ankle, in the foot frame (RON: `(x, z)`).
    pub com: [f64; 2],
    /// [m] l_an: height of the ankle joint above the sole.
    pub ankle_height: f64,
    /// [m] l_ab: distance from the ankle to the heel, along the sole.
    pub heel_length: f64,
    /// [m] l_af: distance from the ankle to the toe, along the sole.
    pub toe_length: f64,
}

/// A planar seven-link biped: trunk, and two identical legs of thigh, shin and foot.
///
/// SI units throughout. Generalized coordinates (order and signs fixed by the method notes):
/// `q = [x_b, z_b, phi_b, hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`; see [`crate::NQ`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Biped {
    /// [m/s^2] Magnitude of gravity, acting along world -z.
    pub gravity: f64,
    /// The trunk (link 0): hip point up to the top.
    pub trunk: Link,
    /// The thigh of each leg (links 1, 2 in the paper): hip to knee.
    pub thigh: Link,
    /// The shin of each leg (links 3, 4): knee to ankle.
    pub shin: Link,
    /// The foot of each leg (links 5, 6).
    pub foot: Foot,
}

impl Biped {
    /// The robot of Huang et al. 1999, Table 1, with the method notes' assumptions:
    /// trunk COM 0.30 m above the hip point, thigh and shin COM at mid-length, foot COM
    /// 0.015 m forward of and 0.05 m below the ankle, g = 9.81 m/s^2.
    ///
    /// Equal to `fixtures/robots/huang1999.ron` (a test checks it).
    pub fn huang1999() -> Biped {
        Biped {
            gravity: 9.81,
            trunk: Link {
                length: 0.60,
                mass: 36.0,
                inertia: 0.69,
                com: [0.0, 0.30],
            },
            thigh: Link {
                length: 0.40,
                mass: 7.0,
                inertia: 0.16,
                com: [0.0, -0.20],
            },
            shin: Link {
                length: 0.40,
                mass: 3.7,
                inertia: 0.08,
                com: [0.0, -0.20],
            },
            foot: Foot {
                mass: 1.3,
                inertia: 0.01,
                com: [0.015, -0.05],
                ankle_height: 0.10,
                heel_length: 0.10,
                toe_length: 0.13,
            },
        }
    }

    /// Parses a RON document and validates it (see [`Biped::validate`]).
    ///
    /// Unknown fields, missing fields and wrong types are parse errors with line and column.
    pub fn from_ron_str(text: &str) -> Result<Biped, ModelError> {
        let biped: Biped = ron::from_str(text).map_err(|e| ModelError::from_ron(&e))?;
        biped.validate()?;
        Ok(biped)
    }

    /// Serializes to pretty RON (the inverse of [`Biped::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a Biped of plain numbers always serializes")
    }

    /// Checks every field: lengths, masses and inertias finite and > 0, centres of mass
    /// finite, gravity finite and >= 0. The error names the first bad field and its value.
    pub fn validate(&self) -> Result<(), ModelError> {
        positive("gravity", self.gravity, true)?;
        for (name, link) in [
            ("trunk", &self.trunk),
            ("thigh", &self.thigh),
            ("shin", &self.shin),
        ] {
            positive(&format!("{name}.length"), link.length, false)?;
            positive(&format!("{name}.mass"), link.mass, false)?;
            positive(&format!("{name}.inertia"), link.inertia, false)?;
            finite(&format!("{name}.com[0]"), link.com[0])?;
            finite(&format!("{name}.com[1]"), link.com[1])?;
        }
        let f = &self.foot;
        positive("foot.mass", f.mass, false)?;
        positive("foot.inertia", f.inertia, false)?;
        finite("foot.com[0]", f.com[0])?;
        finite("foot.com[1]", f.com[1])?;
        positive("foot.ankle_height", f.ankle_height, false)?;
        positive("foot.heel_length", f.heel_length, false)?;
        positive("foot.toe_length", f.toe_length, false)?;
        Ok(())
    }

    /// [kg] Total mass: trunk plus two legs.
    pub fn total_mass(&self) -> f64 {
        self.trunk.mass + 2.0 * (self.thigh.mass + self.shin.mass + self.foot.mass)
    }

    /// [m] Thigh plus shin length: the longest hip-ankle distance.
    pub fn leg_length(&self) -> f64 {
        self.thigh.length + self.shin.length
    }

    /// [m] Hip height above the soles in the zero pose: thigh + shin + ankle height.
    pub fn standing_hip_height(&self) -> f64 {
        self.leg_length() + self.foot.ankle_height
    }

    /// [kg] Link masses in the link order
    /// `[trunk, thigh_R, shin_R, foot_R, thigh_L, shin_L, foot_L]` (see [`crate::NLINKS`]).
    pub fn link_masses(&self) -> [f64; 7] {
        let (t, th, sh, f) = (
            self.trunk.mass,
            self.thigh.mass,
            self.shin.mass,
            self.foot.mass,
        );
        [t, th, sh, f, th, sh, f]
    }

    /// [kg m^2] Link pitch inertias about their centres of mass, in the link order of
    /// [`Biped::link_masses`].
    pub fn link_inertias(&self) -> [f64; 7] {
        let (t, th, sh, f) = (
            self.trunk.inertia,
            self.thigh.inertia,
            self.shin.inertia,
            self.foot.inertia,
        );
        [t, th, sh, f, th, sh, f]
    }

    /// [m] Heel point `(x, z)` in the foot frame (relative to the ankle).
    pub fn heel_point(&self) -> [f64; 2] {
        [-self.foot.heel_length, -self.foot.ankle_height]
    }

    /// [m] Toe point `(x, z)` in the foot frame (relative to the ankle).
    pub fn toe_point(&self) -> [f64; 2] {
        [self.foot.toe_length, -self.foot.ankle_height]
    }
}

fn finite(field: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::invalid(field, value, "a finite number"))
    }
}

fn positive(field: &str, value: f64, allow_zero: bool) -> Result<(), ModelError> {
    let ok = value.is_finite()
        && if allow_zero {
            value >= 0.0
        } else {
            value > 0.0
        };
    if ok {
        Ok(())
    } else if allow_zero {
        Err(ModelError::invalid(field, value, "finite and >= 0"))
    } else {
        Err(ModelError::invalid(field, value, "finite and > 0"))
    }
}
