//! The robot description: the Table 1 fixture, derived quantities, the RON round trip, and
//! every kind of bad document rejected with a message naming the field and value (or the
//! line and column of a parse error).

use walkspec_model::{Biped, ModelError};

const FIXTURE: &str = include_str!("../../../fixtures/robots/huang1999.ron");

/// Sums of a handful of decimal numbers: a few ulps.
const TOL_EXACT: f64 = 1e-12;

/// Parses the fixture with one substring replaced (which must occur).
fn edited(from: &str, to: &str) -> Result<Biped, ModelError> {
    assert!(FIXTURE.contains(from), "fixture lacks {from:?}");
    Biped::from_ron_str(&FIXTURE.replacen(from, to, 1))
}

/// 1-based line of the first occurrence of `needle` in the fixture.
fn line_of(needle: &str) -> usize {
    FIXTURE.lines().position(|l| l.contains(needle)).unwrap() + 1
}

fn check_invalid(err: ModelError, field: &str, value_text: &str) {
    let msg = err.to_string();
    assert!(
        matches!(&err, ModelError::InvalidField { field: f, .. } if f == field),
        "{err:?}"
    );
    assert!(msg.contains(&format!("`{field}` = {value_text} ")), "{msg}");
    assert!(msg.contains("must be finite and > 0"), "{msg}");
    assert!(!msg.ends_with('.'), "{msg}");
}

fn check_parse(err: ModelError, line: usize, needle: &str) {
    let msg = err.to_string();
    match err {
        ModelError::Parse {
            line: l, column, ..
        } => {
            assert_eq!(l, line, "{msg}");
            assert!(column >= 1, "{msg}");
            assert!(
                msg.starts_with(&format!("line {line}, column {column}: ")),
                "{msg}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    assert!(msg.contains(needle), "{msg}");
}

#[test]
fn the_fixture_is_huang1999() {
    assert_eq!(Biped::from_ron_str(FIXTURE).unwrap(), Biped::huang1999());
}

#[test]
fn total_mass_is_60_kg_and_zero_pose_hip_height_is_090_m() {
    let b = Biped::huang1999();
    // 36 + 2 (7.0 + 3.7 + 1.3) kg.
    assert!(
        (b.total_mass() - 60.0).abs() <= TOL_EXACT,
        "{}",
        b.total_mass()
    );
    // l_th + l_sh + l_an = 0.40 + 0.40 + 0.10 m.
    let h = b.standing_hip_height();
    assert!((h - 0.90).abs() <= TOL_EXACT, "{h}");
    assert!((b.leg_length() - 0.80).abs() <= TOL_EXACT);
    assert_eq!(b.heel_point(), [-0.10, -0.10]);
    assert_eq!(b.toe_point(), [0.13, -0.10]);
}

#[test]
fn ron_round_trip_is_exact() {
    let b = Biped::huang1999();
    let text = b.to_ron_string();
    assert_eq!(Biped::from_ron_str(&text).unwrap(), b);
    // Also for awkward values (shortest round-trip float printing).
    let mut odd = b;
    odd.trunk.com = [1.0 / 3.0, -1e-300];
    odd.foot.inertia = 0.1 + 0.2;
    assert_eq!(Biped::from_ron_str(&odd.to_ron_string()).unwrap(), odd);
}

#[test]
fn unknown_field_is_a_parse_error_naming_it() {
    let err = edited("inertia: 0.16,", "inertia: 0.16, colour: 1.0,").unwrap_err();
    check_parse(err, line_of("inertia: 0.16"), "`colour`");
}

#[test]
fn missing_field_is_a_parse_error_naming_it() {
    let err = edited("        ankle_height: 0.10,    // [m] l_an\n", "").unwrap_err();
    // Reported at the foot's closing parenthesis: the line after `toe_length`, which moved
    // up by the removed line.
    check_parse(err, line_of("toe_length"), "`ankle_height`");
}

#[test]
fn wrong_type_is_a_parse_error() {
    let err = edited("mass: 3.7", "mass: \"heavy\"").unwrap_err();
    check_parse(err, line_of("mass: 3.7"), "Expected float");
}

#[test]
fn syntax_error_gives_line_and_column() {
    let err = edited("gravity: 9.81,", "gravity: 9.81,,").unwrap_err();
    let line = line_of("gravity");
    let msg = err.to_string();
    assert!(
        matches!(err, ModelError::Parse { line: l, column: 19, .. } if l == line),
        "{msg}"
    );
}

#[test]
fn brackets_for_com_are_rejected_write_parentheses() {
    // RON reads a fixed-size array `[f64; 2]` as a tuple: `com: (0.0, 0.30)` parses,
    // `com: [0.0, 0.30]` does not (the fixture and the docs use parentheses).
    let err = edited("com: (0.0, 0.30)", "com: [0.0, 0.30]").unwrap_err();
    check_parse(err, line_of("com: (0.0, 0.30)"), "Expected opening `(`");
}

#[test]
fn negative_mass_is_rejected_naming_field_and_value() {
    check_invalid(
        edited("mass: 7.0", "mass: -7.0").unwrap_err(),
        "thigh.mass",
        "-7",
    );
}

#[test]
fn zero_length_is_rejected_naming_field_and_value() {
    check_invalid(
        edited("length: 0.40, mass: 3.7", "length: 0.0, mass: 3.7").unwrap_err(),
        "shin.length",
        "0",
    );
}

#[test]
fn nan_and_inf_are_rejected_naming_field_and_value() {
    check_invalid(
        edited("mass: 36.0", "mass: NaN").unwrap_err(),
        "trunk.mass",
        "NaN",
    );
    check_invalid(
        edited("toe_length: 0.13", "toe_length: inf").unwrap_err(),
        "foot.toe_length",
        "inf",
    );
    let err = edited("com: (0.015, -0.05)", "com: (0.015, -inf)").unwrap_err();
    assert_eq!(
        err.to_string(),
        "field `foot.com[1]` = -inf is invalid: must be a finite number"
    );
}

#[test]
fn every_field_is_validated() {
    type Setter = fn(&mut Biped, f64);
    let fields: [(&str, Setter, bool); 23] = [
        ("gravity", |b, v| b.gravity = v, true),
        ("trunk.length", |b, v| b.trunk.length = v, true),
        ("trunk.mass", |b, v| b.trunk.mass = v, true),
        ("trunk.inertia", |b, v| b.trunk.inertia = v, true),
        ("trunk.com[0]", |b, v| b.trunk.com[0] = v, false),
        ("trunk.com[1]", |b, v| b.trunk.com[1] = v, false),
        ("thigh.length", |b, v| b.thigh.length = v, true),
        ("thigh.mass", |b, v| b.thigh.mass = v, true),
        ("thigh.inertia", |b, v| b.thigh.inertia = v, true),
        ("thigh.com[0]", |b, v| b.thigh.com[0] = v, false),
        ("thigh.com[1]", |b, v| b.thigh.com[1] = v, false),
        ("shin.length", |b, v| b.shin.length = v, true),
        ("shin.mass", |b, v| b.shin.mass = v, true),
        ("shin.inertia", |b, v| b.shin.inertia = v, true),
        ("shin.com[0]", |b, v| b.shin.com[0] = v, false),
        ("shin.com[1]", |b, v| b.shin.com[1] = v, false),
        ("foot.mass", |b, v| b.foot.mass = v, true),
        ("foot.inertia", |b, v| b.foot.inertia = v, true),
        ("foot.com[0]", |b, v| b.foot.com[0] = v, false),
        ("foot.com[1]", |b, v| b.foot.com[1] = v, false),
        ("foot.ankle_height", |b, v| b.foot.ankle_height = v, true),
        ("foot.heel_length", |b, v| b.foot.heel_length = v, true),
        ("foot.toe_length", |b, v| b.foot.toe_length = v, true),
    ];
    for (name, set, positive) in fields {
        let mut b = Biped::huang1999();
        set(&mut b, f64::NAN);
        let err = b.validate().unwrap_err();
        assert!(
            matches!(&err, ModelError::InvalidField { field, .. } if field == name),
            "{name}: {err:?}"
        );
        // Through RON too: the document names the same field.
        assert!(matches!(
            Biped::from_ron_str(&b.to_ron_string()),
            Err(ModelError::InvalidField { field, .. }) if field == name
        ));
        if positive {
            let mut b = Biped::huang1999();
            set(&mut b, -1.0);
            assert!(b.validate().is_err(), "{name} = -1 accepted");
        }
    }
    // Gravity may be zero (a weightless check), lengths may not.
    let mut b = Biped::huang1999();
    b.gravity = 0.0;
    assert!(b.validate().is_ok());
    b.thigh.length = 0.0;
    assert!(b.validate().is_err());
}

#[test]
fn error_type_is_send_sync_static() {
    fn check<T: Send + Sync + 'static + std::error::Error>() {}
    check::<ModelError>();
}

#[test]
fn link_masses_and_inertias_follow_the_link_order() {
    let b = Biped::huang1999();
    let m = b.link_masses();
    assert_eq!(m, [36.0, 7.0, 3.7, 1.3, 7.0, 3.7, 1.3]);
    assert!((m.iter().sum::<f64>() - b.total_mass()).abs() < 1e-12);
    assert_eq!(
        b.link_inertias(),
        [0.69, 0.16, 0.08, 0.01, 0.16, 0.08, 0.01]
    );
}
