//! Errors of walkspec-zmp.

/// Everything that can go wrong in walkspec-zmp.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ZmpError {
    /// The ground would have to pull the robot down (or it is in free fall): the total
    /// vertical ground reaction `sum m_i (zdd_i + g)` is not positive, so no ZMP exists.
    #[error(
        "total vertical ground reaction sum m_i (zdd_i + g) = {vertical_force} N is invalid: must be > 0 N (free fall or pulled down)"
    )]
    NoVerticalLoad {
        /// [N] The total vertical ground reaction implied by the motion.
        vertical_force: f64,
    },
    /// An input (or the ZMP computed from it) is not a finite number.
    #[error("non-finite {what}: must be a finite number")]
    NonFinite {
        /// Which quantity, e.g. `ground_height` or `zmp_x`.
        what: &'static str,
    },
}
