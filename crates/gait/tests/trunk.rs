//! The trunk incline and sway levers: planned with a positive margin, the planned trunk pitch
//! is the parameter, files without them unchanged, bad values named.

use walkspec_gait::{WalkParams, plan};
use walkspec_model::Biped;

fn walk(pitch: f64, sway: f64) -> WalkParams {
    WalkParams {
        trunk_pitch: pitch,
        trunk_sway: sway,
        ..WalkParams::huang1999()
    }
}

#[test]
fn an_inclined_trunk_plans_with_a_positive_margin_at_the_planned_pitch() {
    let b = Biped::huang1999();
    for phi in [0.15, -0.1] {
        let w = walk(phi, 0.0);
        w.validate(&b).unwrap();
        let pattern = plan(&b, &w).unwrap();
        let s = pattern.search();
        assert!(
            s.margin.overall > 0.0,
            "phi {phi}: margin {}",
            s.margin.overall
        );
        let tr = pattern.sample(&b);
        for x in &tr.samples {
            assert_eq!((x.q[2], x.v[2], x.a[2]), (phi, 0.0, 0.0), "t {}", x.t);
        }
        let mid = pattern.eval(0.5 * pattern.duration());
        assert_eq!(mid.q[2], phi);
    }
}

#[test]
fn a_swaying_trunk_plans_and_rests_while_standing() {
    let b = Biped::huang1999();
    let w = walk(0.1, 0.05);
    let pattern = plan(&b, &w).unwrap();
    assert!(pattern.search().margin.overall > 0.0);
    let rest = pattern.eval(0.0);
    assert_eq!((rest.q[2], rest.v[2], rest.a[2]), (0.1, 0.0, 0.0));
    let end = pattern.eval(pattern.duration());
    assert_eq!((end.q[2], end.v[2], end.a[2]), (0.1, 0.0, 0.0));
    let (lo, hi) = pattern
        .sample(&b)
        .samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x.q[2]), h.max(x.q[2]))
        });
    assert!(
        lo < 0.06 && hi > 0.14 && lo >= 0.05 - 1e-12 && hi <= 0.15 + 1e-12,
        "{lo} {hi}"
    );
}

/// A zero incline is the walk of before: omitted from the file, and a file that spells it
/// out plans bit for bit the same pattern.
#[test]
fn a_zero_incline_is_the_upright_walk() {
    let b = Biped::huang1999();
    let w = WalkParams::huang1999();
    let text = w.to_ron_string();
    assert!(!text.contains("trunk"), "{text}");
    let explicit =
        text.trim_end().trim_end_matches(')').to_string() + "trunk_pitch: 0.0, trunk_sway: 0.0,)";
    let parsed = WalkParams::from_ron_str(&explicit).unwrap();
    assert_eq!(parsed, w);
    let (a, c) = (plan(&b, &w).unwrap(), plan(&b, &parsed).unwrap());
    assert_eq!(a.sample(&b), c.sample(&b));
    assert!(a.sample(&b).samples.iter().all(|x| x.q[2] == 0.0));
    let leaning = walk(0.05, 0.0);
    let back = WalkParams::from_ron_str(&leaning.to_ron_string()).unwrap();
    assert_eq!(back, leaning);
}

#[test]
fn bad_trunk_values_name_the_field() {
    let b = Biped::huang1999();
    for (w, expect) in [
        (
            walk(0.6, 0.0),
            "field `trunk_pitch` = 0.6 is invalid: must be finite and in [-0.5, 0.5] rad",
        ),
        (walk(f64::NAN, 0.0), "`trunk_pitch` = NaN"),
        (
            walk(0.0, -0.25),
            "field `trunk_sway` = -0.25 is invalid: must be finite and in [-0.2, 0.2] rad",
        ),
        (walk(0.4, 0.15), "|trunk_pitch| + |trunk_sway| <= 0.5"),
    ] {
        let e = w.validate(&b).unwrap_err().to_string();
        assert!(e.contains(expect), "{e}");
    }
    let mut w = WalkParams::huang1999();
    w.set("T_f", 0.3).unwrap();
    let e = w.validate(&b).unwrap_err().to_string();
    assert!(
        e.contains("heel_toe.T_f") && e.contains("0.3") && e.contains("(0, 0.24)"),
        "{e}"
    );
    w.set("T_f", 0.1).unwrap();
    assert_eq!(w.get("T_f"), Some(0.1));
    w.validate(&b).unwrap();
}
