//! The stable region in the sagittal plane: an interval of the ground under the feet.

use walkspec_model::{Biped, FootPoint, NQ, Side, foot_point};

/// How one foot touches the ground.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum FootContact {
    /// The whole sole is on the ground.
    Flat,
    /// The foot rotates about its toe (heel lifted), as before lift-off.
    ToePivot,
    /// The foot rotates about its heel (toe lifted), as after heel strike.
    HeelPivot,
    /// The foot does not touch the ground.
    Air,
}

impl FootContact {
    /// True unless [`FootContact::Air`].
    pub fn touches(self) -> bool {
        !matches!(self, FootContact::Air)
    }
}

/// Which points of the feet make up the stable region.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum SupportRule {
    /// The convex hull of the soles of every foot in contact (the classic ZMP criterion):
    /// single support `[heel, toe]` of the stance foot, double support `[rear heel, front toe]`.
    /// A pivoting foot contributes its whole sole's extent along x.
    #[default]
    SoleHull,
    /// Only the points that touch: a foot pivoting on its toe (heel) supports at that point
    /// alone, a flat foot over its whole sole.
    PivotAware,
}

/// Support interval `(x_min, x_max)` [m] along world x under rule `rule`, from the heel and
/// toe x positions [m] of both feet in the order `[heel_R, toe_R, heel_L, toe_L]` and the
/// contacts `[right, left]`. `None` when no foot touches the ground. No allocation.
pub fn support_interval_from_points(
    points_x: &[f64; 4],
    contacts: [FootContact; 2],
    rule: SupportRule,
) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (side, contact) in contacts.iter().enumerate() {
        let heel = points_x[2 * side];
        let toe = points_x[2 * side + 1];
        let (use_heel, use_toe) = match (rule, contact) {
            (_, FootContact::Air) => (false, false),
            (SupportRule::SoleHull, _) | (SupportRule::PivotAware, FootContact::Flat) => {
                (true, true)
            }
            (SupportRule::PivotAware, FootContact::ToePivot) => (false, true),
            (SupportRule::PivotAware, FootContact::HeelPivot) => (true, false),
        };
        if use_heel {
            lo = lo.min(heel);
            hi = hi.max(heel);
        }
        if use_toe {
            lo = lo.min(toe);
            hi = hi.max(toe);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Support interval `(x_min, x_max)` [m] of the pose `q` (order of `walkspec_model::NQ`) with
/// foot contacts `[right, left]`, under `rule`; `None` when both feet are in the air.
///
/// The heel and toe points come from the forward kinematics of `q`; whether they touch is
/// what `contacts` says (this function does not check heights).
pub fn support_interval(
    biped: &Biped,
    q: &[f64; NQ],
    contacts: [FootContact; 2],
    rule: SupportRule,
) -> Option<(f64, f64)> {
    let zero = [0.0; NQ];
    let x = |side, point| foot_point(biped, q, &zero, &zero, side, point).pos[0];
    let points = [
        x(Side::Right, FootPoint::Heel),
        x(Side::Right, FootPoint::Toe),
        x(Side::Left, FootPoint::Heel),
        x(Side::Left, FootPoint::Toe),
    ];
    support_interval_from_points(&points, contacts, rule)
}
