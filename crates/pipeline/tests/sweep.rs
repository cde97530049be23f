//! Sweep files: parsing, expansion (plain and dense), override errors naming the series,
//! point and parameter, the bundled figure sweeps, and `run_sweep`'s determinism across
//! thread counts (bitwise).

use walkspec_gait::WalkParams;
use walkspec_model::Biped;
use walkspec_pipeline::{
    HipMode, Inputs, PipelineError, PointOutcome, SweepSpec, expand, expand_for, run_sweep,
    sweep_parameters,
};

fn spec(text: &str) -> Result<SweepSpec, PipelineError> {
    SweepSpec::from_ron_str(text)
}

const SMALL: &str = r#"(
    name: "small",
    set: {"steps": 4},
    hip: [Fixed, Highest(min_knee_bend: 0.1)],
    series: [
        (label: "clearance", points: [{"H_ao": 0.12}, {"H_ao": 0.14}, {"H_ao": 0.16}]),
        (label: "slopes", points: [{"q_b": 0.1, "q_f": 0.1}, {"q_b": 0.3, "q_f": 0.2}]),
    ],
    dense: 4,
)"#;

#[test]
fn expansion_orders_series_then_hip_then_points() {
    let s = spec(SMALL).unwrap();
    let pts = expand(&s, false).unwrap();
    assert_eq!(pts.len(), (3 + 2) * 2);
    let labels: Vec<(&str, HipMode, usize)> = pts
        .iter()
        .map(|p| (p.series.as_str(), p.hip, p.point))
        .collect();
    assert_eq!(labels[0], ("clearance", HipMode::Fixed, 0));
    assert_eq!(labels[2], ("clearance", HipMode::Fixed, 2));
    assert_eq!(
        labels[3],
        ("clearance", HipMode::Highest { min_knee_bend: 0.1 }, 0)
    );
    assert_eq!(labels[6], ("slopes", HipMode::Fixed, 0));
    for (i, p) in pts.iter().enumerate() {
        assert_eq!(p.index, i);
        assert_eq!(
            p.walk.steps, 4,
            "the sweep-wide `set` applies to every point"
        );
    }
    assert_eq!(pts[1].walk.apex_height, 0.14);
    assert_eq!(pts[1].overrides, vec![("H_ao".to_string(), 0.14)]);
    let base = WalkParams::huang1999();
    // Everything not overridden is the default walk's.
    assert_eq!(pts[1].walk.step_length, base.step_length);
    assert_eq!(pts[7].walk.lift_off_slope, 0.3);
    assert_eq!(pts[7].walk.landing_slope, 0.2);
}

#[test]
fn dense_interpolates_between_first_and_last_point() {
    let s = spec(SMALL).unwrap();
    let pts = expand(&s, true).unwrap();
    assert_eq!(pts.len(), (4 + 4) * 2);
    let h: Vec<f64> = pts[..4].iter().map(|p| p.walk.apex_height).collect();
    // Exact ends, evenly spaced inside (the middle point 0.14 of the plain series is not
    // a knot of the dense one).
    assert_eq!(h[0], 0.12);
    assert_eq!(h[3], 0.16);
    let step = (0.16 - 0.12) / 3.0;
    assert!((h[1] - (0.12 + step)).abs() < 1e-15);
    assert!((h[2] - (0.12 + 2.0 * step)).abs() < 1e-15);
    let q_f: Vec<f64> = pts[8..12].iter().map(|p| p.walk.landing_slope).collect();
    assert_eq!(q_f[0], 0.1);
    assert_eq!(q_f[3], 0.2);
}

#[test]
fn unknown_parameter_names_series_point_and_allowed_names() {
    let text = SMALL.replace(r#"{"H_ao": 0.14}"#, r#"{"H_a0": 0.14}"#);
    let e = spec(&text).unwrap_err();
    match &e {
        PipelineError::UnknownParameter {
            series,
            point,
            parameter,
            allowed,
            ..
        } => {
            assert_eq!(series, "clearance");
            assert_eq!(*point, 1);
            assert_eq!(parameter, "H_a0");
            assert!(
                allowed.contains("H_ao") && allowed.contains("q_b"),
                "{allowed}"
            );
        }
        other => panic!("wrong error: {other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.starts_with("sweep `small`, series `clearance`, point 1: unknown parameter `H_a0`")
    );
    assert!(!msg.ends_with('.'));
    // The allowed list is the numeric walk parameters.
    let names = sweep_parameters();
    for n in [
        "H_ao", "H_hmax", "H_hmin", "q_b", "q_f", "L_ao", "T_d", "T_o", "D_s", "T_c",
    ] {
        assert!(names.iter().any(|x| x == n), "{n} missing from {names:?}");
    }
    assert!(!names.iter().any(|x| x == "ground_slopes"));
}

#[test]
fn bad_values_and_shapes_are_errors() {
    // Non-finite value (RON writes NaN as `NaN`).
    let e = spec(&SMALL.replace("0.16", "NaN")).unwrap_err();
    assert!(
        matches!(&e, PipelineError::InvalidParameter { series, point: 2, parameter, .. }
            if series == "clearance" && parameter == "H_ao"),
        "{e}"
    );
    // A value the walk's own validation rejects (it needs the robot: `expand_for`).
    let bad = spec(&SMALL.replace("0.16", "-0.16")).unwrap();
    assert!(expand(&bad, false).is_ok(), "no robot, no range check");
    let e = expand_for(&bad, false, &Biped::huang1999()).unwrap_err();
    assert!(
        matches!(&e, PipelineError::InvalidParameter { series, point: 2, parameter, reason, .. }
            if series == "clearance" && parameter == "H_ao" && reason.contains("H_ao")),
        "{e}"
    );
    // An integer parameter with a fraction.
    let e = spec(&SMALL.replace(r#"{"steps": 4}"#, r#"{"steps": 4.5}"#)).unwrap_err();
    assert!(
        matches!(&e, PipelineError::InvalidParameter { series, parameter, .. }
            if series == "set" && parameter == "steps"),
        "{e}"
    );
    // An empty series.
    let e = spec(&SMALL.replace(
        r#"[{"q_b": 0.1, "q_f": 0.1}, {"q_b": 0.3, "q_f": 0.2}]"#,
        "[]",
    ))
    .unwrap_err();
    assert!(matches!(e, PipelineError::EmptySeries { ref series, .. } if series == "slopes"));
    // Dense needs the same names at both ends.
    let e = spec(&SMALL.replace(r#"{"q_b": 0.3, "q_f": 0.2}"#, r#"{"q_b": 0.3}"#)).unwrap_err();
    assert!(matches!(e, PipelineError::DenseMismatch { .. }), "{e}");
    // dense = 1 is meaningless.
    let e = spec(&SMALL.replace("dense: 4", "dense: 1")).unwrap_err();
    assert!(e.to_string().contains("`dense` = 1"), "{e}");
    // Unknown fields of the file are parse errors with a position.
    let e = spec(&SMALL.replace("set:", "sett:")).unwrap_err();
    assert!(matches!(e, PipelineError::Parse { line: 3, .. }), "{e}");
    // No hip modes.
    let e = spec(&SMALL.replace("[Fixed, Highest(min_knee_bend: 0.1)]", "[]")).unwrap_err();
    assert!(e.to_string().contains("`hip` is empty"), "{e}");
}

#[test]
fn round_trip_through_ron() {
    let s = spec(SMALL).unwrap();
    assert_eq!(spec(&s.to_ron_string()).unwrap(), s);
}

#[test]
fn bundled_figure_sweeps_parse_and_expand() {
    for (name, text) in [
        ("fig7", include_str!("../../../fixtures/sweeps/fig7.ron")),
        ("fig8", include_str!("../../../fixtures/sweeps/fig8.ron")),
        ("fig9", include_str!("../../../fixtures/sweeps/fig9.ron")),
    ] {
        let s = spec(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(s.name, name);
        assert_eq!(s.dense, 25);
        let pts = expand(&s, false).unwrap();
        assert!(pts.len() >= 5, "{name}: {} points", pts.len());
        for p in &pts {
            assert_eq!(p.walk.step_length, 0.5, "{name}");
            assert_eq!(p.walk.step_period, 0.9, "{name}");
        }
        assert_eq!(
            expand(&s, true).unwrap().len(),
            25 * s.series.len() * s.hip.len()
        );
    }
}

fn bits(outcomes: &[PointOutcome]) -> Vec<String> {
    // Every number of every summary as its bit pattern, plus the failure texts.
    outcomes
        .iter()
        .map(|o| match &o.result {
            Ok(s) => format!("{:?}", walkspec_pipeline_bits(s)),
            Err(e) => e.clone(),
        })
        .collect()
}

fn walkspec_pipeline_bits(s: &walkspec_pipeline::PointSummary) -> Vec<u64> {
    let mut v = vec![
        s.x_sd.to_bits(),
        s.x_ed.to_bits(),
        s.margin_steady.to_bits(),
        s.margin_whole.to_bits(),
        s.hip_height.0.to_bits(),
        s.hip_height.1.to_bits(),
        s.base_deviation.x.to_bits(),
        s.base_deviation.z.to_bits(),
        s.base_deviation.pitch.to_bits(),
        s.base_deviation.final_x.to_bits(),
    ];
    for k in &s.steady {
        v.extend([
            k.peak_torque.to_bits(),
            k.peak_speed.to_bits(),
            k.peak_power.to_bits(),
            k.rms_torque.to_bits(),
            k.energy_per_step.to_bits(),
        ]);
    }
    v
}

/// The workers take the points longest first (here the 6-step walk before the 4-step ones),
/// yet the results come back in input order, each point once, with the same bits for one,
/// two and three threads (more threads than the queue keeps busy at the end).
#[test]
fn run_sweep_is_bitwise_identical_for_one_and_two_threads() {
    let text = r#"(
        name: "det",
        set: {"steps": 4},
        hip: [Fixed],
        series: [(label: "clearance", points: [{"H_ao": 0.12}, {"H_ao": 0.15, "steps": 6}, {"H_hmax": 2.0}])],
    )"#;
    // The third point asks for a hip above the legs' reach: it must fail alone.
    let s = spec(text);
    let pts = match s {
        Ok(s) => expand(&s, false).unwrap(),
        Err(e) => panic!("{e}"),
    };
    let base = Inputs::huang1999();
    let count = std::sync::atomic::AtomicUsize::new(0);
    let progress = |n: usize| {
        count.fetch_max(n, std::sync::atomic::Ordering::Relaxed);
    };
    let one = run_sweep(&pts, &base, Some(1), &progress);
    assert_eq!(count.load(std::sync::atomic::Ordering::Relaxed), pts.len());
    let two = run_sweep(&pts, &base, Some(2), &|_| {});
    assert_eq!(one.len(), pts.len());
    for (o, p) in one.iter().zip(&pts) {
        assert_eq!(&o.point, p, "input order");
    }
    assert!(one[0].result.is_ok(), "{:?}", one[0].result);
    assert!(one[1].result.is_ok(), "{:?}", one[1].result);
    assert!(one[2].result.is_err(), "unreachable hip must fail");
    assert_eq!(bits(&one), bits(&two));
    assert_eq!(pts[1].walk.steps, 6);
    let three = run_sweep(&pts, &base, Some(3), &|_| {});
    for (o, p) in three.iter().zip(&pts) {
        assert_eq!(&o.point, p, "input order");
    }
    assert_eq!(bits(&one), bits(&three));
}

#[test]
fn every_bundled_figure_point_plans_and_simulates_upright() {
    // The figure sweeps' plain points (40) on two threads: each must plan, simulate without
    // falling (trunk within FALL_PITCH of the plan) and give finite specifications.
    let base = Inputs::huang1999();
    for text in [
        include_str!("../../../fixtures/sweeps/fig7.ron"),
        include_str!("../../../fixtures/sweeps/fig8.ron"),
        include_str!("../../../fixtures/sweeps/fig9.ron"),
    ] {
        let s = spec(text).unwrap();
        let pts = expand_for(&s, false, &base.robot).unwrap();
        for o in run_sweep(&pts, &base, Some(2), &|_| {}) {
            let r = o
                .result
                .unwrap_or_else(|e| panic!("{} {:?}: {e}", s.name, o.point.overrides));
            for k in r.steady.iter().chain(&r.estimate_steady) {
                assert!(k.peak_torque.is_finite() && k.peak_speed.is_finite());
            }
        }
    }
}

#[test]
fn an_inline_base_walk_replaces_the_default() {
    let mut walk = WalkParams::huang1999();
    walk.steps = 6;
    walk.apex_height = 0.17;
    let text = format!(
        "(name: \"inline\", walk: Some({}), series: [(label: \"q\", points: [{{\"q_b\": 0.2}}])])",
        walk.to_ron_string()
    );
    let s = spec(&text).unwrap();
    let pts = expand(&s, false).unwrap();
    assert_eq!(pts.len(), 1);
    assert_eq!(pts[0].walk.steps, 6);
    assert_eq!(pts[0].walk.apex_height, 0.17);
    assert_eq!(pts[0].walk.lift_off_slope, 0.2);
    assert_eq!(pts[0].hip, HipMode::Fixed, "default hip mode");
}
