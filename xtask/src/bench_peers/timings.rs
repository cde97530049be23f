//! walkspec's own timings, taken in this process: simulation steps with four foot contacts
//! in both modes (mirroring MuJoCo's `stand` and `drop` scenarios) with their accuracy
//! against Dormand-Prince, the gait planner's default walk, and the whole pipeline.

use std::time::Instant;

use anyhow::{Context, Result};
use walkspec_dynamics::{Ground, IntegratorKind, JointTarget, SimParams, Simulator};
use walkspec_model::{Biped, NJ, NQ, NV};

use super::Sizes;
use super::table::Rows;

/// The crouch of MuJoCo's `stand` scenario [rad]: hip -0.25, knee 0.5, ankle -0.25 per leg
/// (soles flat, ankle under the hip), as in `bench_mujoco.c`.
const POSE: [f64; NJ] = [-0.25, 0.5, -0.25, -0.25, 0.5, -0.25];
/// [rad] The symmetry break of `bench_mujoco.c` on the right hip.
const HIP_NUDGE: f64 = 1e-3;
/// [N m/rad] and [N m s/rad]: the PD servos of `biped7.xml` (kp = 1000, kv = 10).
const KP: f64 = 1000.0;
/// See [`KP`].
const KD: f64 = 10.0;
/// [m] Release height of the `drop` scenario above standing, as in `bench_mujoco.c`.
const DROP_LIFT: f64 = 0.10;
/// [s] Simulated time of one episode (the state is reset between episodes, untimed).
const EPISODE: f64 = 2.0;
/// The two walkspec simulation modes.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// All nine coordinates free under PD joint torques (MuJoCo's servo model).
    Torque,
    /// Joints driven along the crouch, base free (the paper's DADS setting).
    Motion,
}

/// One walkspec simulation scenario: an episode of [`EPISODE`] from the crouch, standing
/// (`lift = 0`) or dropped from `lift` [m].
struct Episode {
    sim: Simulator,
    q0: [f64; NQ],
}

impl Episode {
    fn new(kind: IntegratorKind, dt: f64, lift: f64) -> Result<Episode> {
        let params = SimParams {
            integrator: kind,
            dt,
            output_interval: dt,
            rtol: 1e-10,
            atol: 1e-12,
            dt_min: 1e-12,
            ..SimParams::default()
        };
        let mut sim = Simulator::new(&Biped::huang1999(), Ground::huang1999(), params)
            .context("walkspec simulator")?;
        let mut q0 = [0.0; 9];
        q0[3..].copy_from_slice(&POSE);
        q0[3] += HIP_NUDGE;
        q0[1] = sim.static_base_height(&q0).context("standing height")? + lift;
        Ok(Episode { sim, q0 })
    }

    /// Runs `steps` steps of `dt` [s] from the initial state, restarting after every
    /// [`EPISODE`]; returns the time spent stepping [s] and the base `(z, pitch)` after each
    /// step of the last episode into `trace` (if given).
    fn run(
        &mut self,
        mode: Mode,
        dt: f64,
        steps: u64,
        mut trace: Option<&mut Vec<[f64; 2]>>,
    ) -> Result<f64> {
        let per_episode = (EPISODE / dt).round() as u64;
        let mut done = 0;
        let mut spent = 0.0;
        let mut joints = |_t: f64, j: &mut JointTarget| {
            j.q = POSE;
            j.q[0] += HIP_NUDGE;
            j.v = [0.0; 6];
            j.a = [0.0; 6];
        };
        let mut pd = |_t: f64, q: &[f64; NQ], v: &[f64; NV], tau: &mut [f64; NJ]| {
            for j in 0..6 {
                let r = if j == 0 { POSE[0] + HIP_NUDGE } else { POSE[j] };
                tau[j] = KP * (r - q[3 + j]) - KD * v[3 + j];
            }
        };
        while done < steps {
            let n = per_episode.min(steps - done);
            if let Some(tr) = trace.as_deref_mut() {
                tr.clear();
            }
            let mut t = 0.0;
            match mode {
                Mode::Torque => {
                    let mut x = [0.0; 18];
                    x[..9].copy_from_slice(&self.q0);
                    let t0 = Instant::now();
                    for _ in 0..n {
                        self.sim
                            .step_torque_driven(&mut t, &mut x, dt, &mut pd)
                            .context("walkspec torque-driven step")?;
                        if let Some(tr) = trace.as_deref_mut() {
                            tr.push([x[1], x[2]]);
                        }
                    }
                    spent += t0.elapsed().as_secs_f64();
                    std::hint::black_box(&x);
                }
                Mode::Motion => {
                    let mut x = [self.q0[0], self.q0[1], self.q0[2], 0.0, 0.0, 0.0];
                    let t0 = Instant::now();
                    for _ in 0..n {
                        self.sim
                            .step_motion_driven(&mut t, &mut x, dt, &mut joints)
                            .context("walkspec motion-driven step")?;
                        if let Some(tr) = trace.as_deref_mut() {
                            tr.push([x[1], x[2]]);
                        }
                    }
                    spent += t0.elapsed().as_secs_f64();
                    std::hint::black_box(&x);
                }
            }
            done += n;
        }
        Ok(spent)
    }
}

fn mode_name(m: Mode) -> &'static str {
    match m {
        Mode::Torque => "torque",
        Mode::Motion => "motion",
    }
}

fn kind_name(k: IntegratorKind) -> &'static str {
    match k {
        IntegratorKind::SemiImplicitEuler => "Euler",
        IntegratorKind::Rk4 => "RK4",
        _ => "DoPri",
    }
}

/// Simulation steps per second with four contacts, both modes, semi-implicit Euler and RK4,
/// dt 1e-4 and 1e-3, standing and dropped; plus the accuracy of each against a tight
/// Dormand-Prince reference (largest base height error over the drop episode).
pub(super) fn run_walkspec_sim(s: &Sizes, rows: &mut Rows) -> Result<()> {
    for mode in [Mode::Torque, Mode::Motion] {
        for kind in [IntegratorKind::SemiImplicitEuler, IntegratorKind::Rk4] {
            for dt in [1e-4, 1e-3] {
                for (scenario, lift) in [("stand", 0.0), ("drop", DROP_LIFT)] {
                    let key = format!(
                        "ws:sim {} {} {scenario} dt={dt}",
                        mode_name(mode),
                        kind_name(kind)
                    );
                    // A diverging scenario is reported, not fatal: the others still run.
                    let timed = Episode::new(kind, dt, lift)
                        .and_then(|mut ep| ep.run(mode, dt, s.ws_steps, None));
                    match timed {
                        Ok(spent) => rows.push(&key, s.ws_steps as f64 / spent),
                        Err(e) => {
                            rows.note(format!("{}: {e:#}", &key[3..]));
                            rows.push(&format!("div:{key}"), 1.0);
                            continue;
                        }
                    }
                    let acc_key = format!("acc:{key}");
                    if rows.median(&acc_key).is_none() {
                        match accuracy(mode, kind, dt, lift) {
                            Ok(err) => rows.push(&acc_key, err),
                            Err(e) => rows.note(format!("accuracy of {}: {e:#}", &key[3..])),
                        }
                    }
                }
            }
        }
    }
    Ok(())
}

/// [m] Largest base-height error over one episode against Dormand-Prince at rtol 1e-10,
/// both sampled every `dt`.
fn accuracy(mode: Mode, kind: IntegratorKind, dt: f64, lift: f64) -> Result<f64> {
    let steps = (EPISODE / dt).round() as u64;
    let mut a = Vec::with_capacity(steps as usize);
    let mut b = Vec::with_capacity(steps as usize);
    Episode::new(kind, dt, lift)?.run(mode, dt, steps, Some(&mut a))?;
    Episode::new(IntegratorKind::DormandPrince, dt, lift)?.run(mode, dt, steps, Some(&mut b))?;
    Ok(a.iter()
        .zip(&b)
        .map(|(x, y)| (x[0] - y[0]).abs())
        .fold(0.0, f64::max))
}

/// The gait planner on the default walk (pattern and (x_sd, x_ed) search) [ns per plan].
pub(super) fn run_walkspec_plan(s: &Sizes, rows: &mut Rows) -> Result<()> {
    let robot = Biped::huang1999();
    let walk = walkspec_gait::WalkParams::huang1999();
    let mut times = Vec::with_capacity(s.plan_reps);
    for _ in 0..s.plan_reps {
        let t0 = Instant::now();
        let p = walkspec_gait::plan(&robot, &walk).context("planning the default walk")?;
        times.push(t0.elapsed().as_secs_f64() * 1e9);
        std::hint::black_box(&p);
    }
    times.sort_by(f64::total_cmp);
    rows.push("ws:plan default", times[times.len() / 2]);
    rows.note(format!("default walk: {} steps", walk.steps));
    Ok(())
}

/// The whole pipeline on the default walk lengthened to 6 steps (plan with search, settle,
/// motion-driven simulation, specifications, estimate) [ns per run], one workspace reused.
pub(super) fn run_walkspec_pipeline(s: &Sizes, rows: &mut Rows) -> Result<()> {
    let mut inputs = walkspec_pipeline::Inputs::huang1999();
    inputs.walk.steps = 6;
    let mut ws = walkspec_pipeline::Workspace::new(&inputs);
    let reps = s.plan_reps.div_ceil(3);
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        let r = walkspec_pipeline::run_with(&mut ws, &inputs)
            .context("the pipeline on the 6-step walk")?;
        times.push(t0.elapsed().as_secs_f64() * 1e9);
        std::hint::black_box(&r);
    }
    times.sort_by(f64::total_cmp);
    rows.push("ws:pipeline 6 steps", times[times.len() / 2]);
    rows.note(format!(
        "pipeline: simulation with {:?}, dt {} s, output every {} s",
        inputs.sim.integrator, inputs.sim.dt, inputs.sim.output_interval
    ));
    Ok(())
}
