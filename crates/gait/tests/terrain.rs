//! Walks on terrain (slopes and stairs): the bundled fixtures plan with positive margins, the
//! feet rest flat on the local ground and pivot on it, the hip heights are above the local
//! ground, the swing clears every stair nose, the terrain's validation names the field, and
//! a terrain that is level ground in disguise plans as level ground does.

use walkspec_gait::{EventKind, GaitError, Pattern, WalkParams, plan, steady_margin};
use walkspec_model::{Biped, GroundPiece, Motion2, Terrain};

fn fixture(name: &str) -> WalkParams {
    let path = format!(
        "{}/../../fixtures/walks/{name}.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    WalkParams::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// World heel and toe `(x, z)` [m] of a foot with ankle motion `m`.
fn sole(b: &Biped, m: &Motion2) -> [[f64; 2]; 2] {
    let (s, c) = m.pos.pitch.sin_cos();
    let at = |p: [f64; 2]| [m.pos.x + p[0] * c + p[1] * s, m.pos.z - p[0] * s + p[1] * c];
    [at(b.heel_point()), at(b.toe_point())]
}

fn planned(name: &str) -> (WalkParams, Pattern) {
    let b = Biped::huang1999();
    let p = fixture(name);
    p.validate(&b).unwrap();
    let pat = plan(&b, &p).unwrap();
    (p, pat)
}

#[test]
fn both_fixtures_plan_with_a_positive_pivot_aware_margin() {
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let (_, pat) = planned(name);
        let r = pat.search();
        assert!(r.pivot_aware.overall > 0.02, "{name}: {:?}", r.pivot_aware);
        assert!(r.pivot_aware_steady.overall > 0.02, "{name}");
        assert!(r.sole_hull.overall > 0.02, "{name}");
    }
}

#[test]
fn feet_rest_flat_on_the_local_ground_and_pivot_on_it() {
    let b = Biped::huang1999();
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let (p, pat) = planned(name);
        let t = &p.terrain;
        let (tc, td) = (p.step_period, p.double_support);
        for k in 0..p.steps {
            let s = pat.step_time(k);
            let swing = k % 2;
            let stance = 1 - swing;
            // Mid single support: the stance foot flat on the ground under it.
            let m = pat.body(s + 0.5 * (tc + td));
            for q in sole(&b, &m.ankles[stance]) {
                assert!(
                    (q[1] - t.height(q[0])).abs() < 1e-12,
                    "{name} step {k}: {q:?}"
                );
            }
            let slope = t.plane_at(m.ankles[stance].pos.x).slope;
            assert!((m.ankles[stance].pos.pitch + slope).abs() < 1e-12);
            // The toe pivot keeps the toe where it was flat; the heel pivot the heel where
            // it ends flat.
            let before = sole(&b, &pat.body(s - 1e-3).ankles[swing]);
            let after = sole(&b, &pat.body(s + tc + td + 1e-3).ankles[swing]);
            for u in [0.3, 0.6, 0.9] {
                let toe = sole(&b, &pat.body(s + u * td).ankles[swing])[1];
                assert!((toe[0] - before[1][0]).abs() < 1e-12, "{name} {k}");
                assert!((toe[1] - before[1][1]).abs() < 1e-12, "{name} {k}");
                let heel = sole(&b, &pat.body(s + tc + u * 0.5 * td).ankles[swing])[0];
                assert!((heel[0] - after[0][0]).abs() < 1e-12, "{name} {k}");
                assert!((heel[1] - after[0][1]).abs() < 1e-12, "{name} {k}");
            }
            // The landed foot is flat on the ground at its place (k + 2) D_s.
            for q in after {
                assert!(
                    (q[1] - t.height(q[0])).abs() < 1e-12,
                    "{name} step {k}: {q:?}"
                );
            }
        }
    }
}

#[test]
fn hip_heights_are_above_the_local_ground() {
    // Eq. (4)'s knots: H_hmax over the stance place at mid single support, H_hmin over the
    // mean of both places at mid double support (the steady steps, whose knots are the
    // walk's own, not the start's or the stop's).
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let (p, pat) = planned(name);
        let (tc, td, ds) = (p.step_period, p.double_support, p.step_length);
        let h = |j: usize| p.terrain.height(j as f64 * ds);
        for k in 1..p.steps {
            let s = pat.step_time(k);
            let z = pat.body(s + 0.5 * (tc + td)).hip.pos.z;
            assert!(
                (z - h(k + 1) - p.hip_height_max).abs() < 1e-9,
                "{name} {k}: {z}"
            );
            let z = pat.body(s + 0.5 * td).hip.pos.z;
            let mean = 0.5 * (h(k) + h(k + 1));
            assert!(
                (z - mean - p.hip_height_min).abs() < 1e-9,
                "{name} {k}: {z}"
            );
        }
    }
}

#[test]
fn the_swing_clears_every_stair_nose() {
    let b = Biped::huang1999();
    for name in ["stairs_up", "stairs_down"] {
        let (p, pat) = planned(name);
        let c = pat.swing_clearance();
        assert_eq!(c.len(), p.steps);
        for s in &c {
            // Never below the ground (zero only at lift-off and touch-down, on the pivot).
            assert!(s.min_gap > -1e-12, "{name}: {s:?}");
            // Every swing passes over a nose with EDGE_CLEARANCE (2 cm) to spare: the nose
            // via puts the heel 2 cm over it at the first scan time it is past it.
            let g = s.edge_gap.expect("every stair swing passes a nose");
            assert!(g > 0.0199, "{name}: {s:?}");
        }
        // Independently: the sole's vertical gap over each nose, every 0.1 ms of each swing.
        let edges: Vec<[f64; 2]> = p.terrain.edges().collect();
        let mut min = f64::INFINITY;
        for k in 0..p.steps {
            let s = pat.step_time(k);
            for i in 0..=10_000 {
                let t = s + p.double_support + (p.step_period - p.double_support) * i as f64 / 1e4;
                let [h, toe] = sole(&b, &pat.body(t).ankles[k % 2]);
                for e in &edges {
                    if e[0] >= h[0] && e[0] <= toe[0] {
                        let z = h[1] + (toe[1] - h[1]) * (e[0] - h[0]) / (toe[0] - h[0]);
                        min = min.min(z - e[1]);
                    }
                }
            }
        }
        let reported = c
            .iter()
            .filter_map(|s| s.edge_gap)
            .fold(f64::INFINITY, f64::min);
        assert!(min > 0.0199, "{name}: {min}");
        assert!((min - reported).abs() < 1e-3, "{name}: {min} vs {reported}");
    }
    // Level ground: no edges, the sole clears the ground.
    let level = plan(&b, &WalkParams::huang1999()).unwrap();
    for s in level.swing_clearance() {
        assert!(s.edge_gap.is_none() && s.min_gap > -1e-12);
    }
}

#[test]
fn the_landing_heel_comes_down_past_the_nose_without_a_late_jolt() {
    // The landing via: 80 ms before heel strike (down a stair 0.28 s, the fall of the riser
    // at 0.45 g) the heel is already past the stair nose behind its landing point, halfway to
    // it, and comes down onto the tread from there; it passed over the nose 2 cm above it
    // (the swing clearance test). A via that lifted the heel over the nose 40 ms before heel
    // strike made the swing knee's acceleration jump from -80 to +345 rad/s^2 within 15 ms,
    // and the stance hip's torque spike to 295 N m.
    let b = Biped::huang1999();
    for (name, before) in [("stairs_up", 0.08), ("stairs_down", (0.34f64 / 4.4).sqrt())] {
        let (p, pat) = planned(name);
        let noses: Vec<[f64; 2]> = p.terrain.risers().collect();
        let mut strikes = 0;
        for e in pat.contact_events() {
            if e.kind != EventKind::HeelStrike || e.step >= p.steps {
                continue;
            }
            let landing = sole(&b, &pat.body(e.time + 1e-3).ankles[e.step % 2])[0];
            let nose = noses
                .iter()
                .rev()
                .find(|n| n[0] < landing[0])
                .expect("a nose behind every landing");
            if landing[0] - nose[0] > 0.05 {
                // The stop step lands 0.3 m past the last nose: no via needed.
                continue;
            }
            let heel = sole(&b, &pat.body(e.time - before).ankles[e.step % 2])[0];
            assert!(
                (heel[0] - 0.5 * (nose[0] + landing[0])).abs() < 1e-9,
                "{name} step {}: heel {heel:?}, nose {nose:?}, landing {landing:?}",
                e.step
            );
            assert!(heel[1] > landing[1], "{name} step {}: {heel:?}", e.step);
            strikes += 1;
        }
        assert_eq!(strikes, p.steps - 1, "{name}");
    }
    // The planned joint accelerations over the stairs' steady steps stay below 120 rad/s^2
    // up and 220 down (measured: hip 57, knee 94, ankle 71 up; knee 209 down, braking the
    // swing's fall down two risers; the late via's knee reached 345). They exceed level
    // walking's (29, 33, 52 rad/s^2 with the stairs' timing), by at most 3.5 times up.
    let peak = |pat: &Pattern| {
        let (t0, t1) = pat.steady_window();
        let mut m = [0.0f64; 3];
        let n = ((t1 - t0) / 1e-3).round() as usize;
        for i in 0..=n {
            let a = pat.eval(t0 + (t1 - t0) * i as f64 / n as f64).a;
            for j in 0..3 {
                m[j] = m[j].max(a[3 + j].abs()).max(a[6 + j].abs());
            }
        }
        m
    };
    let (p, pat) = planned("stairs_up");
    let mut level = p.clone();
    level.terrain = Terrain::default();
    let (up, flat) = (peak(&pat), peak(&plan(&b, &level).unwrap()));
    let down = peak(&planned("stairs_down").1);
    eprintln!("peak joint accelerations [rad/s^2]: up {up:?}, down {down:?}, level {flat:?}");
    for j in 0..3 {
        assert!(
            up[j] < 120.0 && up[j] < 3.5 * flat[j],
            "joint {j}: {up:?} vs level {flat:?}"
        );
        assert!(down[j] < 220.0, "joint {j}: {down:?}");
    }
}

#[test]
fn a_riser_too_high_for_the_swing_is_rejected() {
    // Steps of 0.15 m are cleared by the swing's via knot; a 0.15 m riser right under the
    // lift-off toe with the apex only just above it (H_ao = l_an + 1 cm over the highest
    // ground) leaves the toe below the nose.
    let b = Biped::huang1999();
    let mut p = fixture("stairs_up");
    p.apex_height = 0.11;
    p.apex_time = 0.3;
    let err = p.validate(&b).unwrap_err().to_string();
    assert!(err.contains("terrain, H_ao"), "{err}");
    assert!(err.contains("below"), "{err}");
}

fn check(f: impl FnOnce(&mut WalkParams), needles: &[&str]) {
    let b = Biped::huang1999();
    let mut p = fixture("stairs_up");
    f(&mut p);
    let err = p.validate(&b).expect_err("must be rejected");
    let msg = err.to_string();
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
    }
    assert!(matches!(
        err,
        GaitError::InvalidField { .. } | GaitError::Relation { .. }
    ));
}

#[test]
fn terrain_validation_names_the_field() {
    check(
        |p| p.terrain.pieces[2].from = 0.4,
        &[
            "`terrain[2].from` = 0.4",
            "greater than terrain[1].from = 0.485",
        ],
    );
    check(
        |p| p.terrain.pieces[0].from = f64::NAN,
        &["`terrain[0].from` = NaN", "finite"],
    );
    check(
        |p| p.terrain.pieces[1].height = 11.0,
        &["`terrain[1].height` = 11", "[-10, 10] m"],
    );
    check(
        |p| p.terrain.pieces[3].slope = 0.5,
        &["`terrain[3].slope` = 0.5", "[-0.35, 0.35] rad"],
    );
    // A riser under a foot place (place 1 at x = 0.3 m has its sole over [0.2, 0.43] m).
    check(
        |p| p.terrain.pieces[0].from = 0.25,
        &["terrain, D_s", "foot place 1", "[0.2000, 0.4300]"],
    );
    // eq. (1)'s slopes given: must be the terrain's (zero on stairs).
    check(
        |p| p.ground_slopes = vec![(0.0, 0.0), (0.0, 0.1), (0.0, 0.0), (0.0, 0.0)],
        &["`ground_slopes[1].1` = 0.1", "0 rad: the foot's pitch"],
    );
    let b = Biped::huang1999();
    let mut p = fixture("ramp_10deg");
    let s = -p.terrain.pieces[0].slope;
    p.ground_slopes = vec![(0.0, s), (0.0, s), (s, s), (s, s)];
    p.validate(&b).unwrap();
    p.ground_slopes[2].0 = 0.0;
    assert!(
        p.validate(&b)
            .unwrap_err()
            .to_string()
            .contains("`ground_slopes[2].0` = 0")
    );
}

#[test]
fn a_walk_without_terrain_is_written_without_it() {
    let p = WalkParams::huang1999();
    assert!(p.terrain.is_level());
    assert!(!p.to_ron_string().contains("terrain"));
    let back = WalkParams::from_ron_str(&p.to_ron_string()).unwrap();
    assert_eq!(back, p);
    // A terrain round-trips.
    let s = fixture("stairs_up");
    assert_eq!(WalkParams::from_ron_str(&s.to_ron_string()).unwrap(), s);
}

#[test]
fn level_ground_written_as_terrain_plans_as_level_ground() {
    // One level piece at z = 0 from far behind, or level pieces meeting 1.5 cm behind every
    // landing heel (the stairs' nose places, flush): the terrain path (per-step swings, the
    // hip over the local ground, the ZMP on the support line) must reproduce the level plan.
    // A boundary on the ground is no edge to clear (it once drew the stairs' late via).
    let b = Biped::huang1999();
    let level = WalkParams::huang1999();
    let one = vec![GroundPiece {
        from: -100.0,
        height: 0.0,
        slope: 0.0,
    }];
    let flush = (1..=6)
        .map(|j| GroundPiece {
            from: j as f64 * level.step_length - b.heel_point()[0].abs() - 0.015,
            height: 0.0,
            slope: 0.0,
        })
        .collect();
    for pieces in [one, flush] {
        let mut flat = level.clone();
        flat.terrain = Terrain { pieces };
        same_plan(&b, &level, &flat);
    }
}

fn same_plan(b: &Biped, level: &WalkParams, flat: &WalkParams) {
    // The objective of the (x_sd, x_ed) search, over a grid: equal to rounding.
    for x_sd in [0.05, 0.12, 0.2, 0.28] {
        for x_ed in [0.05, 0.12, 0.2] {
            let ma = steady_margin(b, level, x_sd, x_ed).unwrap().overall;
            let mc = steady_margin(b, flat, x_sd, x_ed).unwrap().overall;
            assert!((ma - mc).abs() < 1e-12, "({x_sd}, {x_ed}): {ma} vs {mc}");
        }
    }
    let a = plan(b, level).unwrap();
    let c = plan(b, flat).unwrap();
    let (ra, rc) = (a.search(), c.search());
    assert_eq!((ra.x_sd, ra.x_ed), (rc.x_sd, rc.x_ed));
    assert!((ra.steady.overall - rc.steady.overall).abs() < 1e-12);
    // The start's and the stop's searches stop on a flat objective (beyond
    // search.transition_margin the gentlest motion wins), so rounding may move their knots;
    // their margins agree to 1e-6 m.
    assert!((ra.pivot_aware.overall - rc.pivot_aware.overall).abs() < 1e-6);
    assert!((ra.sole_hull.overall - rc.sole_hull.overall).abs() < 1e-6);
    // Over the steady steps the motions are the same.
    let (ws, we) = a.steady_window();
    for i in 0..200 {
        let t = ws + (we - ws) * i as f64 / 199.0;
        let (sa, sc) = (a.eval(t), c.eval(t));
        for j in 0..9 {
            assert!((sa.q[j] - sc.q[j]).abs() < 1e-9, "t {t} q[{j}]");
        }
    }
}
