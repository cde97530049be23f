//! Ground contact (Huang et al. 1999, eqs. 6-8): normal-force laws behind [`NormalLaw`]
//! (spring-damper, eq. 6; Hertz with restitution, eq. 7), tanh friction (eq. 8), and the
//! [`Ground`] configuration (height, slope, laws) read from `fixtures/ground/*.ron`.

use serde::{Deserialize, Serialize};
use walkspec_model::Terrain;

use crate::core_tanh;
use crate::error::DynamicsError;

/// Most pieces a simulated terrain holds ([`GroundTerrain`]).
pub const MAX_TERRAIN_PIECES: usize = 64;

/// The ground's shape when it is not one line: piecewise planes from a walk's terrain
/// (`walkspec_model::Terrain`: level at z = 0 before the first piece, each piece from its
/// `from` [m] with height `height` [m] there and slope `slope` [rad], rising forward), in a
/// fixed-size copyable form. Each contact point meets the plane under its x: depth along
/// that plane's normal, friction along it (a riser's vertical face is not a contact surface:
/// a point that reached under an upper tread would meet that tread from below).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundTerrain {
    from: [f64; MAX_TERRAIN_PIECES],
    height: [f64; MAX_TERRAIN_PIECES],
    slope: [f64; MAX_TERRAIN_PIECES],
    len: usize,
}

impl Default for GroundTerrain {
    fn default() -> Self {
        GroundTerrain {
            from: [0.0; MAX_TERRAIN_PIECES],
            height: [0.0; MAX_TERRAIN_PIECES],
            slope: [0.0; MAX_TERRAIN_PIECES],
            len: 0,
        }
    }
}

impl GroundTerrain {
    /// Whether there are no pieces (the ground is the [`Ground`]'s line).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The plane under world x `x` [m]: a point `(x0, z0)` [m] on it and its slope [rad]
    /// (the level ground at z = 0 before the first piece).
    #[inline]
    pub fn plane(&self, x: f64) -> ([f64; 2], f64) {
        let n = self.from[..self.len].partition_point(|&f| f <= x);
        match n.checked_sub(1) {
            None => ([0.0, 0.0], 0.0),
            Some(i) => ([self.from[i], self.height[i]], self.slope[i]),
        }
    }
}

/// Hertz factor of eq. 7: `(4/3) / (2 (1 - nu^2))` for two like materials with Poisson
/// ratio `nu = 0.3`, rounded as the paper prints it.
pub const HERTZ_FACTOR: f64 = 0.733;

/// A normal-force law: force from penetration depth and its rate.
///
/// `depth` [m] is positive while the point penetrates the ground; `depth_rate` [m/s] is its
/// time derivative (positive while penetrating deeper). Every law returns zero when
/// `depth <= 0`. The force [N] acts along the ground's outward normal (pushing the point out).
pub trait NormalLaw {
    /// [N] Normal force for a penetration `depth` [m] changing at `depth_rate` [m/s].
    fn normal_force(&self, depth: f64, depth_rate: f64) -> f64;

    /// [m] The penetration at which the law carries `force` [N] at rest (zero depth rate):
    /// the inverse of `normal_force(., 0)`; 0 for a non-positive force.
    fn static_depth(&self, force: f64) -> f64;

    /// [-] The exponent `p` of the law at rest, `F = K delta^p`: 1 for the spring-damper,
    /// 1.5 for Hertz.
    fn static_exponent(&self) -> f64;
}

/// Spring-damper normal law (eq. 6): `F_n = K delta + D delta_dot` while `delta > 0`.
///
/// Unclamped, as in the paper: just before separation `delta_dot` is negative and the force
/// can become negative (the ground pulls the foot), which is the paper's argument for eq. 7.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringDamper {
    /// [N/m] Stiffness `K_f`.
    pub stiffness: f64,
    /// [N s/m] Damping `D_f`.
    pub damping: f64,
}

impl NormalLaw for SpringDamper {
    fn normal_force(&self, depth: f64, depth_rate: f64) -> f64 {
        if depth <= 0.0 {
            return 0.0;
        }
        self.stiffness * depth + self.damping * depth_rate
    }

    fn static_depth(&self, force: f64) -> f64 {
        if force > 0.0 {
            force / self.stiffness
        } else {
            0.0
        }
    }

    fn static_exponent(&self) -> f64 {
        1.0
    }
}

/// Young's modulus and restitution normal law (eq. 7), as the method notes decode it:
/// `F_n = 0.733 E sqrt(R) [1 + c g(v_p)] delta^1.5`, `c = (1 - C_r^2) / (1 + C_r^2)`,
/// `g(v_p) = tanh(2.5 v_p / v_t)` for `|v_p| < v_t` and `sign(v_p)` beyond.
///
/// Never negative (`0 <= c <= 1`). For `|v_p| >> v_t` the force is `(1 + c) K delta^1.5` on
/// approach and `(1 - c) K delta^1.5` on rebound, so a dropped body rebounds with speed ratio
/// `sqrt((1 - c) / (1 + c)) = C_r`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hertz {
    /// [Pa] Young's modulus `E_m` of the contacting materials.
    pub youngs_modulus: f64,
    /// [m] Radius of curvature `R` at the contact (the paper's `1/r`).
    pub radius: f64,
    /// [-] Coefficient of restitution `C_r` in [0, 1].
    pub restitution: f64,
    /// [m/s] Transition velocity `v_t` of the damping term.
    pub transition_velocity: f64,
}

impl Hertz {
    /// [N/m^1.5] Hertz stiffness `K = 0.733 E sqrt(R)`.
    #[inline]
    pub fn stiffness(&self) -> f64 {
        HERTZ_FACTOR * self.youngs_modulus * self.radius.sqrt()
    }

    /// [-] Damping ratio `c = (1 - C_r^2) / (1 + C_r^2)` in [0, 1].
    #[inline]
    pub fn damping_ratio(&self) -> f64 {
        let r2 = self.restitution * self.restitution;
        (1.0 - r2) / (1.0 + r2)
    }

    /// [-] The velocity shape `g(v_p)` of eq. 7: `tanh(2.5 v_p / v_t)` inside the transition
    /// band `|v_p| < v_t`, `sign(v_p)` beyond.
    #[inline]
    pub fn velocity_shape(&self, v_p: f64) -> f64 {
        if v_p.abs() < self.transition_velocity {
            core_tanh::tanh(2.5 * v_p / self.transition_velocity)
        } else if v_p > 0.0 {
            1.0
        } else {
            -1.0
        }
    }
}

impl NormalLaw for Hertz {
    #[inline]
    fn normal_force(&self, depth: f64, depth_rate: f64) -> f64 {
        if depth <= 0.0 {
            return 0.0;
        }
        let shape = 1.0 + self.damping_ratio() * self.velocity_shape(depth_rate);
        self.stiffness() * shape * depth * depth.sqrt()
    }

    fn static_depth(&self, force: f64) -> f64 {
        if force > 0.0 {
            (force / self.stiffness()).powf(2.0 / 3.0)
        } else {
            0.0
        }
    }

    fn static_exponent(&self) -> f64 {
        1.5
    }
}

/// The normal law of a [`Ground`], as configured in RON.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum NormalLawConfig {
    /// Spring-damper, eq. 6 (may pull: see [`SpringDamper`]).
    SpringDamper(SpringDamper),
    /// Young's modulus and restitution, eq. 7 (see [`Hertz`]).
    Hertz(Hertz),
}

impl NormalLaw for NormalLawConfig {
    #[inline]
    fn normal_force(&self, depth: f64, depth_rate: f64) -> f64 {
        match self {
            NormalLawConfig::SpringDamper(l) => l.normal_force(depth, depth_rate),
            NormalLawConfig::Hertz(l) => l.normal_force(depth, depth_rate),
        }
    }

    #[inline]
    fn static_depth(&self, force: f64) -> f64 {
        match self {
            NormalLawConfig::SpringDamper(l) => l.static_depth(force),
            NormalLawConfig::Hertz(l) => l.static_depth(force),
        }
    }

    #[inline]
    fn static_exponent(&self) -> f64 {
        match self {
            NormalLawConfig::SpringDamper(l) => l.static_exponent(),
            NormalLawConfig::Hertz(l) => l.static_exponent(),
        }
    }
}

/// Regularized Coulomb friction (eq. 8): `F_f = -mu tanh(v_s / v_t) F_n`, opposing the slip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Friction {
    /// [-] Nominal friction coefficient `mu`.
    pub mu: f64,
    /// [m/s] Transition velocity `v_t` of the tanh.
    pub transition_velocity: f64,
}

impl Friction {
    /// [N] Tangential force for slip velocity `slip` [m/s] (along the ground tangent) under a
    /// normal force `normal` [N]. A non-positive normal force (a pulling spring-damper)
    /// carries no friction.
    #[inline]
    pub fn force(&self, slip: f64, normal: f64) -> f64 {
        -self.mu * core_tanh::tanh(slip / self.transition_velocity) * normal.max(0.0)
    }
}

/// Contact of one point with the ground: geometry and forces.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointContact {
    /// [m] Penetration depth along the ground normal (positive inside the ground).
    pub depth: f64,
    /// [m/s] Rate of the depth (positive while penetrating deeper).
    pub depth_rate: f64,
    /// [m/s] Slip velocity along the ground tangent (+x on level ground).
    pub slip: f64,
    /// [N] Normal force (along the outward normal; negative only for a pulling spring-damper).
    pub normal: f64,
    /// [N] Friction force along the tangent.
    pub tangential: f64,
    /// [N] The total contact force `[fx, fz]` in the world frame.
    pub force: [f64; 2],
}

fn default_zero() -> f64 {
    0.0
}

/// The ground: a straight line in the sagittal plane with a normal law and friction.
///
/// The line runs through `(0, height)` at angle `slope` (positive rising toward +x).
/// Depth is measured along its normal, friction acts along it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ground {
    /// [m] Height of the ground at x = 0 (default 0).
    #[serde(default = "default_zero")]
    pub height: f64,
    /// [rad] Slope, positive rising toward +x, in (-pi/4, pi/4) (default 0: level).
    #[serde(default = "default_zero")]
    pub slope: f64,
    /// The normal-force law.
    pub normal: NormalLawConfig,
    /// The friction law.
    pub friction: Friction,
    /// The ground's shape when it is a walk's terrain (not in ground files: set by
    /// [`Ground::with_terrain`]); empty: the line above.
    #[serde(skip)]
    pub terrain: GroundTerrain,
}

impl Ground {
    /// The project's default ground: the Hertz law (eq. 7) with a hard-rubber sole on a rigid
    /// floor, level at z = 0. Equal to `fixtures/ground/huang1999.ron` (a test checks it).
    ///
    /// E = 2.8e7 Pa and R = 0.05 m give K = 0.733 E sqrt(R) = 4.59e6 N/m^1.5: the 60 kg robot
    /// on its four sole points (147 N each) sinks 1.0 mm. C_r = 0.4, v_t = 0.02 m/s,
    /// mu = 0.9 with v_t = 0.02 m/s (see `docs/method/dynamics-sim.md`).
    pub fn huang1999() -> Ground {
        Ground {
            height: 0.0,
            slope: 0.0,
            normal: NormalLawConfig::Hertz(Hertz {
                youngs_modulus: 2.8e7,
                radius: 0.05,
                restitution: 0.4,
                transition_velocity: 0.02,
            }),
            friction: Friction {
                mu: 0.9,
                transition_velocity: 0.02,
            },
            terrain: GroundTerrain::default(),
        }
    }

    /// A spring-damper ground (eq. 6) equal to `fixtures/ground/spring_damper.ron`:
    /// K = 1.5e5 N/m (1 mm under 147 N), D = 3000 N s/m (about critical for the 15 kg a
    /// point carries), same friction as [`Ground::huang1999`].
    pub fn spring_damper() -> Ground {
        Ground {
            normal: NormalLawConfig::SpringDamper(SpringDamper {
                stiffness: 1.5e5,
                damping: 3000.0,
            }),
            ..Ground::huang1999()
        }
    }

    /// Parses a RON document and validates it (see [`Ground::validate`]).
    ///
    /// Unknown fields, missing fields and wrong types are parse errors with line and column.
    pub fn from_ron_str(text: &str) -> Result<Ground, DynamicsError> {
        let g: Ground = ron::from_str(text).map_err(|e| DynamicsError::from_ron(&e))?;
        g.validate()?;
        Ok(g)
    }

    /// Serializes to pretty RON (the inverse of [`Ground::from_ron_str`]).
    pub fn to_ron_string(&self) -> String {
        ron::ser::to_string_pretty(self, ron::ser::PrettyConfig::default())
            .expect("a Ground of plain numbers always serializes")
    }

    /// Checks every field; the error names the first bad field, its value and the range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        check("height", self.height, f64::is_finite, "finite [m]")?;
        check(
            "slope",
            self.slope,
            |s| s.is_finite() && s.abs() < std::f64::consts::FRAC_PI_4,
            "finite and in (-pi/4, pi/4) rad",
        )?;
        match &self.normal {
            NormalLawConfig::SpringDamper(l) => {
                check("normal.stiffness", l.stiffness, pos, "finite and > 0 N/m")?;
                check("normal.damping", l.damping, nonneg, "finite and >= 0 N s/m")?;
            }
            NormalLawConfig::Hertz(l) => {
                check(
                    "normal.youngs_modulus",
                    l.youngs_modulus,
                    pos,
                    "finite and > 0 Pa",
                )?;
                check("normal.radius", l.radius, pos, "finite and > 0 m")?;
                check(
                    "normal.restitution",
                    l.restitution,
                    |c| (0.0..=1.0).contains(&c),
                    "in [0, 1]",
                )?;
                check(
                    "normal.transition_velocity",
                    l.transition_velocity,
                    pos,
                    "finite and > 0 m/s",
                )?;
            }
        }
        check("friction.mu", self.friction.mu, nonneg, "finite and >= 0")?;
        check(
            "friction.transition_velocity",
            self.friction.transition_velocity,
            pos,
            "finite and > 0 m/s",
        )?;
        Ok(())
    }

    /// This ground with the shape of `terrain` (its laws unchanged). A level terrain gives
    /// the ground back unchanged. Errors: a terrain on a ground whose own `height` or
    /// `slope` is not 0 (the terrain replaces the line); more than [`MAX_TERRAIN_PIECES`]
    /// pieces; a non-finite piece.
    pub fn with_terrain(&self, terrain: &Terrain) -> Result<Ground, DynamicsError> {
        if terrain.is_level() {
            return Ok(*self);
        }
        for (name, v) in [("height", self.height), ("slope", self.slope)] {
            if v != 0.0 {
                return Err(DynamicsError::invalid(
                    name,
                    v,
                    "0 with a walk's terrain (the terrain gives the ground's shape)",
                ));
            }
        }
        let n = terrain.pieces.len();
        if n > MAX_TERRAIN_PIECES {
            return Err(DynamicsError::invalid(
                "terrain (pieces)",
                n as f64,
                format!("at most {MAX_TERRAIN_PIECES}"),
            ));
        }
        let mut t = GroundTerrain::default();
        for (i, p) in terrain.pieces.iter().enumerate() {
            for (name, v) in [("from", p.from), ("height", p.height), ("slope", p.slope)] {
                if !v.is_finite() {
                    return Err(DynamicsError::invalid(
                        format!("terrain[{i}].{name}"),
                        v,
                        "finite",
                    ));
                }
            }
            t.from[i] = p.from;
            t.height[i] = p.height;
            t.slope[i] = p.slope;
        }
        t.len = n;
        Ok(Ground {
            terrain: t,
            ..*self
        })
    }

    /// The ground line under world x `x` [m]: a point `(x0, z0)` [m] on it and its slope
    /// [rad] (`((0, height), slope)` without a terrain).
    #[inline]
    pub fn plane_at(&self, x: f64) -> ([f64; 2], f64) {
        if self.terrain.is_empty() {
            ([0.0, self.height], self.slope)
        } else {
            self.terrain.plane(x)
        }
    }

    /// [m] Ground height at world x `x` [m].
    #[inline]
    pub fn height_at(&self, x: f64) -> f64 {
        if self.terrain.is_empty() {
            self.height + x * self.slope.tan()
        } else {
            let (p, s) = self.terrain.plane(x);
            p[1] + (x - p[0]) * s.tan()
        }
    }

    /// [-] Unit outward normal of the ground under world x `x` [m].
    #[inline]
    pub fn normal_at(&self, x: f64) -> [f64; 2] {
        if self.terrain.is_empty() {
            self.normal_direction()
        } else {
            let (_, s) = self.terrain.plane(x);
            [-s.sin(), s.cos()]
        }
    }

    /// [-] Unit tangent `(cos slope, sin slope)` of the ground line, world frame.
    #[inline]
    pub fn tangent(&self) -> [f64; 2] {
        [self.slope.cos(), self.slope.sin()]
    }

    /// [-] Unit outward normal `(-sin slope, cos slope)` of the ground line, world frame.
    #[inline]
    pub fn normal_direction(&self) -> [f64; 2] {
        let (s, c) = sin_cos_of_slope(self.slope);
        [-s, c]
    }

    /// [m] Penetration depth of the world point `pos` [m] (positive below the line).
    #[inline]
    pub fn depth(&self, pos: [f64; 2]) -> f64 {
        if !self.terrain.is_empty() {
            let (p, s) = self.terrain.plane(pos[0]);
            let (sn, c) = s.sin_cos();
            return -(-sn * (pos[0] - p[0]) + c * (pos[1] - p[1]));
        }
        let n = self.normal_direction();
        -(pos[0] * n[0] + (pos[1] - self.height) * n[1])
    }

    /// Contact state and force of a point at world position `pos` [m] moving at `vel` [m/s].
    #[inline]
    pub fn contact(&self, pos: [f64; 2], vel: [f64; 2]) -> PointContact {
        let (origin, slope) = if self.terrain.is_empty() {
            ([0.0, self.height], self.slope)
        } else {
            self.terrain.plane(pos[0])
        };
        let (s, c) = sin_cos_of_slope(slope);
        let n = [-s, c];
        let t = [c, s];
        let depth = -((pos[0] - origin[0]) * n[0] + (pos[1] - origin[1]) * n[1]);
        let depth_rate = -(vel[0] * n[0] + vel[1] * n[1]);
        let slip = vel[0] * t[0] + vel[1] * t[1];
        if depth <= 0.0 {
            return PointContact {
                depth,
                depth_rate,
                slip,
                ..PointContact::default()
            };
        }
        let normal = self.normal.normal_force(depth, depth_rate);
        let tangential = self.friction.force(slip, normal);
        PointContact {
            depth,
            depth_rate,
            slip,
            normal,
            tangential,
            force: [
                normal * n[0] + tangential * t[0],
                normal * n[1] + tangential * t[1],
            ],
        }
    }
}

/// `slope.sin_cos()`, without the libm call on level ground (`+0.0`, where it is exactly
/// `(0, 1)`): a contact is evaluated four times per right-hand side.
#[inline(always)]
fn sin_cos_of_slope(slope: f64) -> (f64, f64) {
    if slope.to_bits() == 0 {
        (0.0, 1.0)
    } else {
        slope.sin_cos()
    }
}

fn pos(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn nonneg(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}

fn check(
    field: &str,
    value: f64,
    ok: impl Fn(f64) -> bool,
    allowed: &str,
) -> Result<(), DynamicsError> {
    if ok(value) {
        Ok(())
    } else {
        Err(DynamicsError::invalid(field, value, allowed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative tolerance of closed-form force evaluations: a few ulps of f64 arithmetic.
    const TOL_FORMULA: f64 = 1e-12;

    fn hertz() -> Hertz {
        match Ground::huang1999().normal {
            NormalLawConfig::Hertz(h) => h,
            NormalLawConfig::SpringDamper(_) => unreachable!("huang1999 is Hertz"),
        }
    }

    #[test]
    fn fixtures_equal_constructors() {
        let text = include_str!("../../../fixtures/ground/huang1999.ron");
        assert_eq!(Ground::from_ron_str(text).unwrap(), Ground::huang1999());
        let text = include_str!("../../../fixtures/ground/spring_damper.ron");
        assert_eq!(Ground::from_ron_str(text).unwrap(), Ground::spring_damper());
    }

    #[test]
    fn ron_round_trip_and_defaults() {
        let g = Ground::huang1999();
        assert_eq!(Ground::from_ron_str(&g.to_ron_string()).unwrap(), g);
        let text = "(normal: SpringDamper((stiffness: 1e5, damping: 10.0)), \
                    friction: (mu: 0.5, transition_velocity: 0.01))";
        let g = Ground::from_ron_str(text).unwrap();
        assert_eq!(g.height, 0.0);
        assert_eq!(g.slope, 0.0);
    }

    #[test]
    fn unknown_field_and_bad_values_are_errors() {
        let text = "(heigth: 0.0, normal: SpringDamper((stiffness: 1e5, damping: 10.0)), \
                    friction: (mu: 0.5, transition_velocity: 0.01))";
        assert!(matches!(
            Ground::from_ron_str(text),
            Err(DynamicsError::Parse { .. })
        ));
        let mut g = Ground::huang1999();
        if let NormalLawConfig::Hertz(h) = &mut g.normal {
            h.restitution = 1.5;
        }
        let e = g.validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "field `normal.restitution` = 1.5 is invalid: must be in [0, 1]"
        );
        let mut g = Ground::huang1999();
        g.slope = 1.0;
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("`slope` = 1")
        );
        let mut g = Ground::huang1999();
        g.friction.transition_velocity = 0.0;
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("friction.transition_velocity")
        );
    }

    #[test]
    fn default_ground_sinks_about_a_millimetre_standing() {
        let h = hertz();
        // 60 kg on four points at rest.
        let per_point = 60.0 * 9.81 / 4.0;
        let depth = (per_point / h.stiffness()).powf(2.0 / 3.0);
        assert!((0.9e-3..1.1e-3).contains(&depth), "depth {depth}");
        assert!((h.normal_force(depth, 0.0) - per_point).abs() < TOL_FORMULA * per_point);
    }

    #[test]
    fn hertz_formula_and_bands() {
        let h = hertz();
        let k = 0.733 * 2.8e7 * 0.05_f64.sqrt();
        assert!((h.stiffness() - k).abs() < TOL_FORMULA * k);
        let c = (1.0 - 0.16) / (1.0 + 0.16);
        assert!((h.damping_ratio() - c).abs() < TOL_FORMULA);
        let d: f64 = 2e-3;
        let base = k * d.powf(1.5);
        // Beyond the transition velocity: (1 +/- c) K delta^1.5 exactly.
        assert!((h.normal_force(d, 0.5) - (1.0 + c) * base).abs() < TOL_FORMULA * base);
        assert!((h.normal_force(d, -0.5) - (1.0 - c) * base).abs() < TOL_FORMULA * base);
        // Inside: tanh(2.5 v / v_t).
        let v = 0.01;
        let expect = (1.0 + c * (2.5 * v / 0.02_f64).tanh()) * base;
        assert!((h.normal_force(d, v) - expect).abs() < TOL_FORMULA * base);
        assert_eq!(h.normal_force(0.0, 1.0), 0.0);
        assert_eq!(h.normal_force(-1e-3, 1.0), 0.0);
    }

    #[test]
    fn static_depth_inverts_the_law_at_rest() {
        let laws = [
            NormalLawConfig::Hertz(hertz()),
            Ground::spring_damper().normal,
        ];
        for law in laws {
            for f in [1e-3, 1.0, 147.0, 600.0, 2e4] {
                let d = law.static_depth(f);
                assert!(d > 0.0);
                assert!(
                    (law.normal_force(d, 0.0) - f).abs() < TOL_FORMULA * f,
                    "{law:?} {f}"
                );
                // F = K delta^p: doubling the depth multiplies the force by 2^p.
                let ratio = law.normal_force(2.0 * d, 0.0) / f;
                assert!((ratio - 2f64.powf(law.static_exponent())).abs() < 1e-9);
            }
            assert_eq!(law.static_depth(0.0), 0.0);
            assert_eq!(law.static_depth(-5.0), 0.0);
        }
    }

    #[test]
    fn hertz_never_negative_spring_damper_can_pull() {
        let h = hertz();
        let sd = SpringDamper {
            stiffness: 1.5e5,
            damping: 3000.0,
        };
        // A separating contact: shallow, moving out fast.
        let (d, rate) = (1e-4, -0.5);
        assert!(sd.normal_force(d, rate) < -1000.0);
        for i in 0..=200 {
            let rate = -2.0 + 0.02 * f64::from(i);
            for depth in [1e-6, 1e-4, 1e-3, 1e-2] {
                assert!(h.normal_force(depth, rate) >= 0.0);
            }
        }
    }

    #[test]
    fn friction_opposes_slip_and_saturates() {
        let f = Friction {
            mu: 0.9,
            transition_velocity: 0.02,
        };
        assert!(f.force(0.1, 100.0) < 0.0);
        assert!(f.force(-0.1, 100.0) > 0.0);
        assert!((f.force(10.0, 100.0) + 90.0).abs() < 1e-9);
        assert_eq!(f.force(1.0, -5.0), 0.0);
        assert_eq!(f.force(0.0, 100.0), 0.0);
    }

    #[test]
    fn sloped_ground_geometry() {
        let mut g = Ground::huang1999();
        g.slope = 0.1;
        g.height = 0.2;
        // A point on the line at x = 1 has zero depth; moving along the normal changes it 1:1.
        let on = [1.0, 0.2 + 0.1_f64.tan()];
        assert!(g.depth(on).abs() < 1e-15);
        let n = g.normal_direction();
        let inside = [on[0] - 1e-3 * n[0], on[1] - 1e-3 * n[1]];
        let c = g.contact(inside, [0.0, 0.0]);
        assert!((c.depth - 1e-3).abs() < 1e-15);
        // At rest the force is along the normal.
        assert!((c.force[0] / c.force[1] - n[0] / n[1]).abs() < 1e-12);
        // Slip along the tangent gives friction opposite to it.
        let t = g.tangent();
        let c = g.contact(inside, [t[0], t[1]]);
        assert!((c.slip - 1.0).abs() < 1e-15);
        assert!(c.tangential < 0.0);
        // Above the ground: nothing.
        let c = g.contact([0.0, 0.5], [0.0, -1.0]);
        assert_eq!(c.force, [0.0, 0.0]);
    }
}
