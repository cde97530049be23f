//! The planned default walk through the public API: margins, rest at both ends, analytic
//! joint derivatives against finite differences, the ZMP against momentum rates, the search
//! against a brute-force grid, determinism, and the highest hip.

use walkspec_gait::{FootContact, Phase, WalkParams, highest_hip, plan, plan_with};
use walkspec_model::{Biped, NQ, link_states};

fn robot() -> Biped {
    Biped::huang1999()
}

#[test]
fn default_walk_has_a_positive_sole_hull_margin() {
    let b = robot();
    let p = WalkParams::huang1999();
    let pattern = plan(&b, &p).unwrap();
    let s = pattern.search();
    eprintln!(
        "x_sd {:.4} x_ed {:.4} whole {:?} steady {:?} pivot-aware {:?} candidates {}",
        s.x_sd, s.x_ed, s.margin, s.steady, s.pivot_aware, s.candidates
    );
    assert!(
        s.margin.overall > 0.02,
        "whole-walk margin {}",
        s.margin.overall
    );
    assert!(s.steady.overall >= s.margin.overall);
    assert!(s.margin.single >= s.margin.overall && s.margin.double >= s.margin.overall);
    // The pivot-aware rule is strictly harder (a diagnostic, see docs/method/zmp.md).
    assert!(s.pivot_aware.overall < s.margin.overall);
    assert!(s.x_sd > 0.0 && s.x_sd < p.step_length && s.x_ed > 0.0 && s.x_ed < p.step_length);
    // The sampled trajectory reproduces the report exactly.
    let tr = pattern.sample(&b);
    let n = (pattern.duration() * p.sample_rate + 1e-9).floor() as usize + 1;
    assert_eq!(tr.samples.len(), n);
    let min = tr
        .samples
        .iter()
        .map(|x| x.margin)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(min, s.margin.overall);
    let (ws, we) = pattern.steady_window();
    assert!((we - ws - 2.0 * p.step_period).abs() < 1e-12);
    assert_eq!(ws, pattern.step_time(1));
    assert_eq!(pattern.walking_window().0, pattern.step_time(0));
    assert!((pattern.step_time(0) - (p.stand + p.step_period)).abs() < 1e-12);
    // At step 1's start the right foot lands (heel strike) and the left starts its toe pivot.
    let s1 = pattern.eval(pattern.step_time(1) + 1e-6);
    assert_eq!(s1.contacts, [FootContact::HeelPivot, FootContact::ToePivot]);
}

#[test]
fn starts_and_ends_standing_still() {
    let b = robot();
    let pattern = plan(&b, &WalkParams::huang1999()).unwrap();
    let d = pattern.duration();
    let first = pattern.eval(0.0);
    let last = pattern.eval(d);
    for t in [-1.0, 0.0, 0.25, 0.5] {
        let s = pattern.eval(t);
        assert_eq!(s.q, first.q);
        assert_eq!(s.v, [0.0; NQ]);
        assert_eq!(s.a, [0.0; NQ]);
        assert_eq!(s.phase, Phase::Stand);
        assert_eq!(s.contacts, [FootContact::Flat; 2]);
    }
    for t in [d - 0.25, d, d + 3.0] {
        let s = pattern.eval(t);
        assert_eq!(s.q, last.q);
        assert_eq!(s.v, [0.0; NQ]);
        assert_eq!(s.a, [0.0; NQ]);
        assert_eq!(s.phase, Phase::Stand);
    }
    // Feet D_s apart at both ends: ankle x from forward kinematics.
    let p = pattern.params();
    let ankle =
        |q: &[f64; NQ], side| walkspec_model::ankle_motion(&b, q, &[0.0; NQ], &[0.0; NQ], side).pos;
    use walkspec_model::Side::{Left, Right};
    assert!((ankle(&first.q, Right).x - 0.0).abs() < 1e-12);
    assert!((ankle(&first.q, Left).x - p.step_length).abs() < 1e-12);
    let n = p.steps as f64;
    let (r, l) = (ankle(&last.q, Right).x, ankle(&last.q, Left).x);
    assert!((r.min(l) - n * p.step_length).abs() < 1e-12);
    assert!((r.max(l) - (n + 1.0) * p.step_length).abs() < 1e-12);
}

#[test]
fn joint_speeds_and_accelerations_match_finite_differences() {
    let b = robot();
    let pattern = plan(&b, &WalkParams::huang1999()).unwrap();
    // Central differences with h = 1e-6 s: truncation ~h^2 |d3/dt3| < 1e-9; rounding
    // ~1e-16 |q| / h ~ 1e-10 for speeds, ~1e-16 |v| / h ~ 1e-9 for accelerations. A knot
    // (a jump of the jerk, up to ~1e3 rad/s^3) inside [t - h, t + h] would add up to
    // h |jump| / 2 ~ 5e-4 to the acceleration difference; the times 0.3 + 0.00731 k used
    // here stay clear of the knots (measured worst: 1.8e-9 rad/s and 8.2e-9 rad/s^2).
    let h = 1e-6;
    let (tol_v, tol_a) = (1e-8, 1e-7);
    let mut worst = (0.0f64, 0.0f64);
    let mut t = 0.3;
    while t < pattern.duration() {
        let (m, c, pl) = (pattern.eval(t - h), pattern.eval(t), pattern.eval(t + h));
        for i in 0..NQ {
            let v = (pl.q[i] - m.q[i]) / (2.0 * h);
            let a = (pl.v[i] - m.v[i]) / (2.0 * h);
            worst.0 = worst.0.max((v - c.v[i]).abs());
            worst.1 = worst.1.max((a - c.a[i]).abs());
        }
        t += 0.00731;
    }
    eprintln!("worst speed / acceleration error vs finite differences: {worst:?}");
    assert!(
        worst.0 < tol_v && worst.1 < tol_a,
        "worst speed / acceleration error {worst:?}"
    );
}

/// Linear momentum (x, z) and angular momentum about the origin of the pattern at `t`.
fn momenta(b: &Biped, pattern: &walkspec_gait::Pattern, t: f64) -> ([f64; 2], f64) {
    let s = pattern.eval(t);
    let links = link_states(b, &s.q, &s.v, &[0.0; NQ]);
    let m = walkspec_zmp::link_masses(b);
    let inertia = [
        b.trunk.inertia,
        b.thigh.inertia,
        b.shin.inertia,
        b.foot.inertia,
        b.thigh.inertia,
        b.shin.inertia,
        b.foot.inertia,
    ];
    let mut p = [0.0; 2];
    let mut l = 0.0;
    for i in 0..7 {
        let k = &links[i];
        p[0] += m[i] * k.com_vel[0];
        p[1] += m[i] * k.com_vel[1];
        l += m[i] * (k.com[1] * k.com_vel[0] - k.com[0] * k.com_vel[1]) + inertia[i] * k.pitch_rate;
    }
    (p, l)
}

#[test]
fn zmp_matches_momentum_rates_along_the_walk() {
    let b = robot();
    let pattern = plan(&b, &WalkParams::huang1999()).unwrap();
    let tr = pattern.sample(&b);
    let m = walkspec_zmp::link_masses(&b);
    let mtot: f64 = m.iter().sum();
    let g = b.gravity;
    // Central differences of momenta with h = 1e-5 s: truncation h^2 |d3 P/dt3| and rounding
    // ~1e-16 * 50 / 1e-5 give ground-reaction errors below ~1e-3 N on ~600 N, so the ZMP
    // agrees to ~1e-6 m; near a knot the jerk jump adds ~h |jump| m z / (M g) < 1e-5 m.
    let tol = 2e-5;
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for s in tr.samples.iter().step_by(7) {
        let (pp, lp) = momenta(&b, &pattern, s.t + h);
        let (pm, lm) = momenta(&b, &pattern, s.t - h);
        let fx = (pp[0] - pm[0]) / (2.0 * h);
        let fz = (pp[1] - pm[1]) / (2.0 * h) + mtot * g;
        let dl = (lp - lm) / (2.0 * h);
        let links = link_states(&b, &s.q, &[0.0; NQ], &[0.0; NQ]);
        let grav: f64 = (0..7).map(|i| m[i] * g * links[i].com[0]).sum();
        let x = -(dl - grav) / fz;
        let _ = fx;
        worst = worst.max((x - s.zmp_x).abs());
    }
    eprintln!("worst ZMP difference to momentum rates: {worst} m");
    assert!(worst < tol, "worst ZMP difference {worst} m");
}

/// Best `(margin, x_sd, x_ed)` over a square grid of `(2 half + 1)^2` points of spacing
/// `step` centred on `centre`, clipped to the search ranges.
fn grid_best(
    b: &Biped,
    p: &WalkParams,
    centre: (f64, f64),
    half: i32,
    step: f64,
) -> (f64, f64, f64) {
    let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in -half..=half {
        for j in -half..=half {
            let (sd, ed) = (centre.0 + i as f64 * step, centre.1 + j as f64 * step);
            if sd < p.search.x_sd.0
                || sd > p.search.x_sd.1
                || ed < p.search.x_ed.0
                || ed > p.search.x_ed.1
            {
                continue;
            }
            if let Ok(pt) = plan_with(b, p, sd, ed) {
                let m = pt.search().margin.overall;
                if m > best.0 {
                    best = (m, sd, ed);
                }
            }
        }
    }
    best
}

#[test]
fn search_matches_a_brute_force_grid() {
    let b = robot();
    let p = WalkParams::huang1999();
    let pattern = plan(&b, &p).unwrap();
    let s = pattern.search();
    // Coarse grid over the whole search range (0.02 m): nothing better anywhere.
    let (lo, hi) = p.search.x_sd;
    let mid = (0.5 * (lo + hi), 0.5 * (p.search.x_ed.0 + p.search.x_ed.1));
    let coarse = grid_best(&b, &p, mid, 7, 0.02);
    // Fine grid (1 mm) around the search's optimum: the optimum sits on a narrow diagonal
    // ridge, so the grid's best point may lie one diagonal cell away from the true maximum.
    let step = 0.001;
    let fine = grid_best(&b, &p, (s.x_sd, s.x_ed), 10, step);
    eprintln!(
        "search {:?} coarse {coarse:?} fine {fine:?}",
        (s.margin.overall, s.x_sd, s.x_ed)
    );
    assert!(s.margin.overall >= coarse.0 && s.margin.overall >= fine.0 - 1e-12);
    assert!(
        (s.x_sd - fine.1).abs() <= 2.0 * step && (s.x_ed - fine.2).abs() <= 2.0 * step,
        "the search and the fine grid disagree by more than the grid step"
    );
}

#[test]
fn same_result_for_any_thread_count() {
    let b = robot();
    let p = WalkParams::huang1999();
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| plan(&b, &p).unwrap())
    };
    let one = run(1);
    let four = run(4);
    assert_eq!(one.search(), four.search());
    assert_eq!(one.eval(3.0), four.eval(3.0));
}

#[test]
fn highest_hip_keeps_the_knee_bent_and_the_margin_positive() {
    let b = robot();
    let p = WalkParams::huang1999();
    let min_bend = 0.1;
    let high = highest_hip(&b, &p, min_bend).unwrap();
    let span = p.hip_height_max - p.hip_height_min;
    assert!((high.hip_height_max - high.hip_height_min - span).abs() < 1e-12);
    assert!(
        high.hip_height_min > p.hip_height_min,
        "{}",
        high.hip_height_min
    );
    let pattern = plan(&b, &high).unwrap();
    assert!(pattern.search().margin.overall > 0.0);
    let tr = pattern.sample(&b);
    let knee = tr
        .samples
        .iter()
        .map(|s| s.q[4].min(s.q[7]))
        .fold(f64::INFINITY, f64::min);
    assert!(knee >= min_bend, "knee {knee}");
    eprintln!(
        "highest hip: H_hmin {:.4} H_hmax {:.4}, min knee {knee:.4}",
        high.hip_height_min, high.hip_height_max
    );
    // 1 mm higher breaks a condition (the bisection's resolution is 0.1 mm).
    let mut higher = high.clone();
    higher.hip_height_min += 1e-3;
    higher.hip_height_max += 1e-3;
    let broken = match plan(&b, &higher) {
        Err(_) => true,
        Ok(pt) => {
            pt.search().margin.overall <= 0.0
                || pt
                    .sample(&b)
                    .samples
                    .iter()
                    .any(|s| s.q[4].min(s.q[7]) < min_bend)
        }
    };
    assert!(broken);
}
