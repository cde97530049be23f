//! The output of a run: [`SimOutput`] (samples at a fixed interval, preallocated) and the
//! per-state [`Sample`] it is filled from, checked for finiteness on the way in.

use crate::error::{DynamicsError, StateSnapshot};
use crate::integrate::IntegratorStats;
use walkspec_model::{NJ, NQ, NV};

/// The output of a simulation: samples at a fixed interval, independent of the steps.
///
/// Every field is a vector with one entry per sample, in time order. Vectors are reserved
/// to their final length before a run starts.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimOutput {
    /// [s] Sample times.
    pub t: Vec<f64>,
    /// [m, m, rad, rad x 6] Generalized coordinates.
    pub q: Vec<[f64; NQ]>,
    /// [m/s, m/s, rad/s x 7] Generalized velocities.
    pub v: Vec<[f64; NV]>,
    /// [m/s^2, m/s^2, rad/s^2 x 7] Generalized accelerations.
    pub a: Vec<[f64; NV]>,
    /// [N m] Joint torques `[hip_R, knee_R, ankle_R, hip_L, knee_L, ankle_L]`: those the
    /// drives must supply (motion-driven) or the controller applied (torque-driven).
    pub tau: Vec<[f64; NJ]>,
    /// [N] World-frame contact forces `[fx, fz]` on `[heel_R, toe_R, heel_L, toe_L]`.
    pub contact_force: Vec<[[f64; 2]; 4]>,
    /// [m] Penetration depth per point (negative: above the ground).
    pub penetration: Vec<[f64; 4]>,
    /// [m] Centre of pressure x: `sum F_n,k x_k / sum F_n,k` over the contact points' world x;
    /// `None` when the total normal force is not positive (no contact).
    pub cop_x: Vec<Option<f64>>,
    /// [N] Total normal force `sum F_n,k` (along the ground normal).
    pub normal_force: Vec<f64>,
    /// Integrator work of the run (steps, RHS evaluations including one per sample).
    pub stats: IntegratorStats,
}

impl SimOutput {
    /// An empty output with room for `samples` samples.
    pub fn with_capacity(samples: usize) -> Self {
        SimOutput {
            t: Vec::with_capacity(samples),
            q: Vec::with_capacity(samples),
            v: Vec::with_capacity(samples),
            a: Vec::with_capacity(samples),
            tau: Vec::with_capacity(samples),
            contact_force: Vec::with_capacity(samples),
            penetration: Vec::with_capacity(samples),
            cop_x: Vec::with_capacity(samples),
            normal_force: Vec::with_capacity(samples),
            stats: IntegratorStats::default(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Removes every sample, keeping the capacity.
    pub fn clear(&mut self) {
        self.t.clear();
        self.q.clear();
        self.v.clear();
        self.a.clear();
        self.tau.clear();
        self.contact_force.clear();
        self.penetration.clear();
        self.cop_x.clear();
        self.normal_force.clear();
        self.stats = IntegratorStats::default();
    }

    /// Reserves room for `samples` samples in total.
    pub(super) fn reserve_total(&mut self, samples: usize) {
        let more = samples.saturating_sub(self.t.len());
        self.t.reserve(more);
        self.q.reserve(more);
        self.v.reserve(more);
        self.a.reserve(more);
        self.tau.reserve(more);
        self.contact_force.reserve(more);
        self.penetration.reserve(more);
        self.cop_x.reserve(more);
        self.normal_force.reserve(more);
    }

    /// Appends `s`, or stops with [`DynamicsError::Diverged`] (nothing appended) if any of
    /// its entries is not finite.
    pub(super) fn push_checked(&mut self, s: &Sample) -> Result<(), DynamicsError> {
        if !s.is_finite() {
            return Err(DynamicsError::Diverged {
                time: s.t,
                reason: "non-finite acceleration, torque or contact force".into(),
                state: Box::new(StateSnapshot { q: s.q, v: s.v }),
            });
        }
        self.t.push(s.t);
        self.q.push(s.q);
        self.v.push(s.v);
        self.a.push(s.a);
        self.tau.push(s.tau);
        self.contact_force.push(s.forces);
        self.penetration.push(s.depth);
        self.cop_x.push(s.cop_x);
        self.normal_force.push(s.normal_force);
        Ok(())
    }
}

/// Everything evaluated at one state: one future row of [`SimOutput`].
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Sample {
    /// [s] Time.
    pub(super) t: f64,
    /// [m, m, rad x 7] Generalized coordinates.
    pub(super) q: [f64; NQ],
    /// [m/s, m/s, rad/s x 7] Generalized velocities.
    pub(super) v: [f64; NV],
    /// [m/s^2, m/s^2, rad/s^2 x 7] Generalized accelerations.
    pub(super) a: [f64; NV],
    /// [N m] Joint torques.
    pub(super) tau: [f64; NJ],
    /// [N] Contact forces `(fx, fz)` of the four points.
    pub(super) forces: [[f64; 2]; 4],
    /// [m] Penetration depths of the four points.
    pub(super) depth: [f64; 4],
    /// [m] Centre of pressure x, if in contact.
    pub(super) cop_x: Option<f64>,
    /// [N] Total normal force.
    pub(super) normal_force: f64,
}

impl Sample {
    fn is_finite(&self) -> bool {
        self.q
            .iter()
            .chain(&self.v)
            .chain(&self.a)
            .chain(&self.tau)
            .chain(self.forces.iter().flatten())
            .chain(&self.depth)
            .all(|x| x.is_finite())
            && self.normal_force.is_finite()
    }
}
