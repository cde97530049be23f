//! The planned default walk through the public API: margins, rest at both ends, analytic
//! joint derivatives against finite differences, the ZMP against momentum rates, the search
//! against a brute-force grid, determinism, and the highest hip.

use walkspec_gait::{
    EventKind, FootContact, HIGHEST_HIP_MARGIN, HeelToe, Phase, SupportRule, WalkParams,
    highest_hip, plan, steady_margin,
};
use walkspec_model::{Biped, NQ, Side, link_states};

fn robot() -> Biped {
    Biped::huang1999()
}

/// The default walk's required pivot-aware margin at every sample, standing to standing.
const MIN_MARGIN: f64 = 0.010;

#[test]
fn default_walk_has_a_pivot_aware_margin_everywhere() {
    let b = robot();
    let p = WalkParams::huang1999();
    let pattern = plan(&b, &p).unwrap();
    let s = pattern.search();
    eprintln!(
        "hip {:?}\nwhole {:?}\nsteady {:?}\nstart {:?}\nstop {:?}\nsole hull {:?}\ncandidates {}",
        s.hip, s.margin, s.steady, s.start, s.stop, s.sole_hull, s.candidates
    );
    assert_eq!(s.rule, SupportRule::PivotAware);
    assert_eq!(
        pattern.heel_toe(),
        HeelToe::Sequential {
            flat_time: 0.5 * p.double_support
        }
    );
    assert!(
        s.margin.overall >= MIN_MARGIN,
        "whole-walk margin {}",
        s.margin.overall
    );
    assert_eq!(s.margin, s.pivot_aware);
    // The whole walk is the start, the steady steps, the periodic steps between and the
    // stop: its minimum is theirs (the steady window repeats between them).
    let parts = s.start.overall.min(s.steady.overall).min(s.stop.overall);
    assert!(
        (s.margin.overall - parts).abs() < 1e-9,
        "{} vs {parts}",
        s.margin.overall
    );
    // The sole hull contains the pivot-aware support: its margin is never smaller.
    assert!(s.sole_hull.overall >= s.pivot_aware.overall);
    assert!(s.x_sd > 0.0 && s.x_sd < p.step_length && s.x_ed > 0.0 && s.x_ed < p.step_length);
    // The sampled trajectory reproduces the report exactly, the ZMP recomputed from it.
    let tr = pattern.sample(&b);
    let n = (pattern.duration() * p.sample_rate + 1e-9).floor() as usize + 1;
    assert_eq!(tr.samples.len(), n);
    let min = |f: fn(&walkspec_gait::TrajectorySample) -> f64| {
        tr.samples.iter().map(f).fold(f64::INFINITY, f64::min)
    };
    assert_eq!(min(|x| x.margin), s.margin.overall);
    assert_eq!(min(|x| x.margin_pivot_aware), s.pivot_aware.overall);
    assert_eq!(min(|x| x.margin_sole_hull), s.sole_hull.overall);
    // Recomputed independently from q, v, a of every sample with the zmp crate.
    for x in &tr.samples {
        let z = walkspec_zmp::zmp_x(&b, &x.q, &x.v, &x.a, 0.0).unwrap();
        let region =
            walkspec_zmp::support_interval(&b, &x.q, x.contacts, SupportRule::PivotAware).unwrap();
        let m = walkspec_zmp::signed_margin(z, region);
        assert!(m >= MIN_MARGIN, "t {}: margin {m}", x.t);
        assert!(
            (m - x.margin).abs() < 1e-9,
            "t {}: {m} vs {}",
            x.t,
            x.margin
        );
    }
    let (ws, we) = pattern.steady_window();
    assert!((we - ws - 2.0 * p.step_period).abs() < 1e-12);
    assert_eq!(ws, pattern.step_time(1));
    assert_eq!(pattern.walking_window().0, pattern.step_time(0));
    assert!((pattern.step_time(0) - (p.stand + p.step_period)).abs() < 1e-12);
    // At step 1's start the right foot lands (heel strike) and the left stays flat until
    // the right is flat; then the left heel lifts.
    let t1 = pattern.step_time(1);
    assert_eq!(
        pattern.eval(t1 + 1e-6).contacts,
        [FootContact::HeelPivot, FootContact::Flat]
    );
    assert_eq!(
        pattern.eval(t1 + 0.5 * p.double_support + 1e-6).contacts,
        [FootContact::Flat, FootContact::ToePivot]
    );
}

#[test]
fn contact_events_follow_the_heel_toe_timing() {
    let b = robot();
    let p = WalkParams::huang1999();
    let pattern = plan(&b, &p).unwrap();
    let ev = pattern.contact_events();
    assert_eq!(ev.len(), 4 * p.steps);
    let tf = 0.5 * p.double_support;
    for k in 0..p.steps {
        let s = pattern.step_time(k);
        let mine: Vec<_> = ev.iter().filter(|e| e.step == k).collect();
        let side = if k % 2 == 0 { Side::Right } else { Side::Left };
        let expect = [
            (s + tf, EventKind::HeelLift),
            (s + p.double_support, EventKind::ToeOff),
            (s + p.step_period, EventKind::HeelStrike),
            (s + p.step_period + tf, EventKind::FootFlat),
        ];
        for (e, (t, kind)) in mine.iter().zip(expect) {
            assert_eq!(e.kind, kind);
            assert_eq!(e.side, side);
            assert!(
                (e.time - t).abs() < 1e-12,
                "step {k} {kind:?}: {} vs {t}",
                e.time
            );
        }
    }
    // Time order; at the same instant (foot flat of one foot = heel lift of the other) the
    // right foot's event comes first.
    assert!(ev.windows(2).all(|w| w[0].time <= w[1].time));
    // The contacts the pattern reports change exactly at the events.
    for e in &ev {
        let idx = if e.side == Side::Right { 0 } else { 1 };
        let (before, after) = (pattern.eval(e.time - 1e-6), pattern.eval(e.time + 1e-6));
        assert_ne!(before.contacts[idx], after.contacts[idx], "{e:?}");
    }
    // The paper's simultaneous pivots: heel lift at the step's start, foot flat at T_d.
    let paper = plan(&b, &p.paper_timing()).unwrap();
    let ev = paper.contact_events();
    assert_eq!(ev[0].kind, EventKind::HeelLift);
    assert!((ev[0].time - paper.step_time(0)).abs() < 1e-12);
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
    // Central differences with h = 1e-6 s: truncation ~h^2 |d3/dt3| / 6 < 2e-8 for joint
    // jerks up to 1e5 rad/s^3; rounding ~eps_q / h where the leg IK's acos amplifies the
    // rounding of q to ~1e-14 rad when a knee is bent little (1 / sin(knee / 2)): ~1e-8 for
    // speeds, ~1e-7 for accelerations. A wrong analytic term would be of order 1e-2.
    // A knot (a jump of the jerk) inside [t - h, t + h] would add up to h |jump| / 2 to the
    // acceleration difference; the times 0.3 + 0.00731 k used here stay clear of the knots.
    let h = 1e-6;
    let (tol_v, tol_a) = (5e-8, 5e-7);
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

/// Best `(steady margin, x_sd, x_ed)` over a square grid of `(2 half + 1)^2` points of
/// spacing `step` centred on `centre`, clipped to the search ranges.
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
            if let Ok(m) = steady_margin(b, p, sd, ed)
                && m.overall > best.0
            {
                best = (m.overall, sd, ed);
            }
        }
    }
    best
}

/// The search's steady margin against a coarse grid over the whole range and a fine grid
/// around the coarse grid's best; returns `(search, fine)`.
fn brute_force(b: &Biped, p: &WalkParams, coarse_step: f64) -> ((f64, f64, f64), (f64, f64, f64)) {
    let pattern = plan(b, p).unwrap();
    let s = pattern.search();
    let (lo, hi) = p.search.x_sd;
    let mid = (0.5 * (lo + hi), 0.5 * (p.search.x_ed.0 + p.search.x_ed.1));
    let half = ((hi - lo) / (2.0 * coarse_step)).ceil() as i32;
    let coarse = grid_best(b, p, mid, half, coarse_step);
    let fine = grid_best(b, p, (coarse.1, coarse.2), 10, 0.001);
    let search = (s.steady.overall, s.x_sd, s.x_ed);
    eprintln!("search {search:?} coarse {coarse:?} fine {fine:?}");
    // The report's steady margin is the objective's value at the chosen point.
    let again = steady_margin(b, p, s.x_sd, s.x_ed).unwrap();
    assert!((again.overall - s.steady.overall).abs() < 1e-9);
    (search, fine)
}

#[test]
fn search_matches_a_brute_force_grid() {
    let b = robot();
    let p = WalkParams::huang1999();
    let (search, fine) = brute_force(&b, &p, 0.01);
    // The compass search refines to 1e-4 m on a smooth ridge: at least as good as a 1 mm
    // grid around the coarse optimum, up to the grid's resolution of the ridge (0.5 mm).
    assert!(
        search.0 >= fine.0 - 5e-4,
        "search {search:?} vs fine grid {fine:?}"
    );
}

/// The issue's case (paper timing, sole-hull rule, 8 steps, T_d 0.18 s, T_o 0.54 s,
/// L_ao 0.45 m, H_ao 0.16 m, q_b = q_f = 0.30 rad, hip 0.74 / 0.78 m): the steady steps are
/// no longer limited by the start-up.
fn issue_case() -> WalkParams {
    let mut p = WalkParams::huang1999().paper_timing();
    p.steps = 8;
    p.double_support = 0.18;
    p.apex_time = 0.54;
    p.apex_forward = 0.45;
    p.apex_height = 0.16;
    p.lift_off_slope = 0.30;
    p.landing_slope = 0.30;
    p
}

#[test]
fn paper_timing_steady_margin_matches_a_fine_grid_and_high_hips_plan() {
    let b = robot();
    let p = issue_case();
    let (search, fine) = brute_force(&b, &p, 0.005);
    assert!(
        search.0 >= fine.0 - 0.005,
        "search {search:?} vs fine grid {fine:?}"
    );
    // The candidate the start-up used to veto (the issue's, 68 mm of steady margin here):
    // feasible, and the search does at least as well.
    let m = steady_margin(&b, &p, 0.1915, 0.1510).unwrap();
    assert!(m.overall > 0.06 && search.0 >= m.overall, "{m:?}");
    // Hips the steady steps reach plan, start and stop included, with a positive margin.
    for (lo, hi) in [(0.80, 0.82), (0.82, 0.84)] {
        let mut q = p.clone();
        q.hip_height_min = lo;
        q.hip_height_max = hi;
        let pattern = plan(&b, &q).unwrap();
        let s = pattern.search();
        eprintln!("hip {lo}/{hi}: whole {:?} steady {:?}", s.margin, s.steady);
        assert!(s.margin.overall > 0.0, "{lo}/{hi}: {:?}", s.margin);
    }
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
fn highest_hip_keeps_the_knee_bent_and_the_margin_above_its_floor() {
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
    assert!(pattern.search().margin.overall >= HIGHEST_HIP_MARGIN);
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
    // 2 mm higher breaks a condition (the bisection's resolution is 1 mm).
    let mut higher = high.clone();
    higher.hip_height_min += 2e-3;
    higher.hip_height_max += 2e-3;
    let broken = match plan(&b, &higher) {
        Err(_) => true,
        Ok(pt) => {
            pt.search().margin.overall < HIGHEST_HIP_MARGIN
                || pt
                    .sample(&b)
                    .samples
                    .iter()
                    .any(|s| s.q[4].min(s.q[7]) < min_bend)
        }
    };
    assert!(broken);
}

/// With `search.crouch = 0` the rest height's box is one value, so its difference point lies
/// outside it; the transitions' search must still linearise there and shape the start and
/// the stop as with the default crouch (an earlier version required the point inside the box
/// and stopped at the first guess: -354 mm).
#[test]
fn transitions_are_searched_without_crouch() {
    let b = robot();
    let mut p = WalkParams::huang1999();
    p.search.crouch = 0.0;
    let fixed = plan(&b, &p).unwrap();
    let free = plan(&b, &WalkParams::huang1999()).unwrap();
    let (m0, m1) = (fixed.search().margin.overall, free.search().margin.overall);
    assert!(m0 > 0.025, "margin without crouch {m0} m");
    assert!((m0 - m1).abs() < 1e-3, "{m0} vs {m1} m");
    assert_eq!(fixed.search().hip.start.rest_z, p.hip_height_min);
    assert_eq!(fixed.search().hip.stop.rest_z, p.hip_height_min);
}

/// Below the highest hip every height works: the whole walk's planned margin does not dip
/// under [`HIGHEST_HIP_MARGIN`] anywhere in the 20 mm below it (1 mm steps), on three of
/// Fig. 9's walks (equal slopes of 0.35 rad, the default; 0.45 rad; q_f = 0.2 rad). Before the
/// transitions' SLP survived its QP's breakdown and linearised beside a knee bound, 7, 8
/// and 3 of these 21 heights lost their start or stop (margins of -30 to -80 mm between
/// feasible neighbours), so the height the root search reported depended on where it
/// happened to probe.
#[test]
fn every_height_below_the_highest_hip_is_feasible() {
    let b = robot();
    for (q_b, q_f) in [(0.35, 0.35), (0.45, 0.45), (0.35, 0.2)] {
        let mut p = WalkParams::huang1999();
        p.lift_off_slope = q_b;
        p.landing_slope = q_f;
        let top = highest_hip(&b, &p, 0.1).unwrap();
        for mm in 0..=20 {
            let mut q = top.clone();
            q.hip_height_min -= 1e-3 * mm as f64;
            q.hip_height_max -= 1e-3 * mm as f64;
            let m = plan(&b, &q).unwrap().search().margin.overall;
            assert!(
                m >= HIGHEST_HIP_MARGIN,
                "q_b {q_b}, q_f {q_f}: {mm} mm below the highest hip (H_hmax {:.4} m) the margin is {m:.5} m",
                top.hip_height_max
            );
        }
    }
}

/// `WalkParams::PARAMETERS` are exactly the numeric fields of the walk file, and `set` /
/// `get` reach each of them (the list in `params.rs` cannot drift from the struct).
#[test]
fn parameters_are_the_numeric_fields_of_the_walk_file() {
    let walk = WalkParams::huang1999();
    let text = ron::to_string(&walk).unwrap();
    let value: ron::Value = ron::from_str(&text).unwrap();
    let ron::Value::Map(map) = value else {
        panic!("a walk serializes to a map: {text}")
    };
    let mut numeric: Vec<String> = map
        .iter()
        .filter_map(|(k, v)| match (k, v) {
            (ron::Value::String(name), ron::Value::Number(_)) => Some(name.clone()),
            _ => None,
        })
        .collect();
    // Beside the top-level numbers: the heel-toe split `T_f` (inside `heel_toe`) and the
    // trunk's pitch and sway (omitted from the file when 0, as in this walk).
    assert!(!text.contains("trunk_"), "{text}");
    numeric.extend(["T_f", "trunk_pitch", "trunk_sway"].map(String::from));
    numeric.sort();
    assert_eq!(numeric, WalkParams::PARAMETERS);
    for (i, name) in WalkParams::PARAMETERS.iter().enumerate() {
        let mut w = walk.clone();
        let value = 1000.0 + i as f64; // integral, so `steps` takes it too
        w.set(name, value).unwrap();
        assert_eq!(w.get(name), Some(value), "{name}");
        // Exactly this field changed: the serialized walk differs from the original in
        // this field's value only.
        let mut back = walk.clone();
        back.set(name, walk.get(name).unwrap()).unwrap();
        if *name == "T_f" {
            // Setting the effective split writes it out: the same timing, now explicit.
            assert_eq!(back.heel_toe(), walk.heel_toe());
            assert_eq!(back.heel_toe, Some(walk.heel_toe()));
            back.heel_toe = None;
        }
        assert_eq!(back, walk, "{name}");
        for other in WalkParams::PARAMETERS.iter().filter(|o| *o != name) {
            if (*name, *other) == ("T_d", "T_f") {
                // Without `heel_toe` the effective split follows T_d: T_f = T_d / 2.
                assert_eq!(w.get(other), Some(0.5 * value));
                continue;
            }
            assert_eq!(w.get(other), walk.get(other), "{name} changed {other}");
        }
    }
}

#[test]
fn set_rejects_unknown_names_non_finite_values_and_fractional_steps() {
    let mut w = WalkParams::huang1999();
    let e = w.set("H_a0", 0.2).unwrap_err().to_string();
    assert!(
        e.starts_with("unknown walk parameter `H_a0`; allowed: D_s, H_ao,"),
        "{e}"
    );
    let e = w.set("T_c", f64::NAN).unwrap_err().to_string();
    assert_eq!(e, "field `T_c` = NaN is invalid: must be finite");
    let e = w.set("steps", 4.5).unwrap_err().to_string();
    assert_eq!(
        e,
        "field `steps` = 4.5 is invalid: must be a non-negative integer"
    );
    let e = w.set("steps", -4.0).unwrap_err().to_string();
    assert_eq!(
        e,
        "field `steps` = -4 is invalid: must be a non-negative integer"
    );
    assert_eq!(w, WalkParams::huang1999(), "a rejected set changes nothing");
    w.set("steps", 6.0).unwrap();
    assert_eq!(w.steps, 6);
}

/// The screening plan has `plan`'s steady steps: the same `(x_sd, x_ed)` and, over the steady
/// window, the same joint motion and margins to rounding, for upright and leaning walks.
#[test]
fn the_screening_plan_has_the_plans_steady_steps() {
    let robot = walkspec_model::Biped::huang1999();
    for (pitch, hmax) in [(0.0, 0.78), (0.1, 0.78), (-0.05, 0.76), (0.0, 0.80)] {
        let mut walk = walkspec_gait::WalkParams::huang1999();
        walk.trunk_pitch = pitch;
        walk.hip_height_max = hmax;
        let full = walkspec_gait::plan(&robot, &walk).unwrap();
        let quick = walkspec_gait::plan_for_screening(&robot, &walk).unwrap();
        assert_eq!(full.search().x_sd, quick.search().x_sd);
        assert_eq!(full.search().x_ed, quick.search().x_ed);
        assert!((full.search().steady.overall - quick.search().steady.overall).abs() < 1e-12);
        assert!(quick.search().candidates < full.search().candidates);
        let (t0, t1) = full.steady_window();
        let n = ((t1 - t0) * walk.sample_rate).round() as usize;
        for k in 0..=n {
            let t = t0 + k as f64 / walk.sample_rate;
            let (a, b) = (full.eval(t), quick.eval(t));
            for i in 0..9 {
                // Positions to 1e-12 (m, rad), rates and accelerations to 1e-9 (their scale is
                // 1-100 /s, /s^2).
                assert!((a.q[i] - b.q[i]).abs() < 1e-12, "q[{i}] at {t}");
                assert!((a.v[i] - b.v[i]).abs() < 1e-9, "v[{i}] at {t}");
                assert!((a.a[i] - b.a[i]).abs() < 1e-9, "a[{i}] at {t}");
            }
        }
    }
}
