//! Bad walking parameters: one test per validation rule, each checking that the message
//! names the field (as written in files) and the rule; RON parsing errors with line and
//! column; the error type is Send + Sync.

use walkspec_gait::{GaitError, WalkParams, highest_hip, plan, plan_with};
use walkspec_model::Biped;

/// Validates `p` modified by `f`, expects an error whose message contains every `needle`.
fn check(f: impl FnOnce(&mut WalkParams), needles: &[&str]) {
    let b = Biped::huang1999();
    let mut p = WalkParams::huang1999();
    f(&mut p);
    let err = p.validate(&b).expect_err("must be rejected");
    let msg = err.to_string();
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} lacks {n:?}");
    }
    assert!(!msg.ends_with('.'), "message ends with a period: {msg}");
    // plan() validates first and reports the same error.
    assert_eq!(plan(&b, &p).unwrap_err().to_string(), msg);
}

#[test]
fn the_default_is_valid() {
    WalkParams::huang1999()
        .validate(&Biped::huang1999())
        .unwrap();
}

#[test]
fn steps() {
    check(|p| p.steps = 3, &["`steps` = 3", "[4, 1000]"]);
}

#[test]
fn step_length() {
    check(|p| p.step_length = -0.5, &["`D_s` = -0.5", "(0, 2]"]);
    check(|p| p.step_length = f64::NAN, &["`D_s` = NaN", "finite"]);
}

#[test]
fn step_period() {
    check(|p| p.step_period = 0.0, &["`T_c` = 0", "(0, 10]"]);
}

#[test]
fn double_support() {
    check(|p| p.double_support = 0.0, &["`T_d` = 0", "(0, 0.9)"]);
    check(|p| p.double_support = 0.95, &["`T_d` = 0.95"]);
}

#[test]
fn apex_time_between_double_support_and_period() {
    check(|p| p.apex_time = 0.2, &["T_d < T_o < T_c", "T_o = 0.2 s"]);
    check(|p| p.apex_time = 0.9, &["T_d < T_o < T_c", "T_c = 0.9 s"]);
    check(|p| p.apex_time = f64::INFINITY, &["`T_o` = inf", "finite"]);
}

#[test]
fn apex_forward() {
    check(|p| p.apex_forward = 1.2, &["`L_ao` = 1.2", "(0, 1)"]);
    check(|p| p.apex_forward = 0.0, &["`L_ao` = 0"]);
}

#[test]
fn apex_height_above_the_ankle_height() {
    check(|p| p.apex_height = 0.1, &["`H_ao` = 0.1", "l_an"]);
}

#[test]
fn foot_slopes() {
    check(|p| p.lift_off_slope = -0.1, &["`q_b` = -0.1", "rad"]);
    check(|p| p.landing_slope = 2.0, &["`q_f` = 2", "rad"]);
}

#[test]
fn hip_heights() {
    check(|p| p.hip_height_min = 0.0, &["`H_hmin` = 0"]);
    check(
        |p| {
            p.hip_height_min = 0.8;
            p.hip_height_max = 0.7;
        },
        &["H_hmin <= H_hmax", "H_hmin = 0.8 m", "H_hmax = 0.7 m"],
    );
    check(
        |p| {
            p.hip_height_min = 0.8;
            p.hip_height_max = 0.95;
        },
        &["`H_hmax` = 0.95", "legs straight"],
    );
}

#[test]
fn hip_too_high_for_the_legs() {
    // Straight legs at the middle of single support are possible, but not with the feet
    // D_s apart in double support: the message names the time and the distances.
    check(
        |p| {
            p.hip_height_min = 0.86;
            p.hip_height_max = 0.88;
        },
        &[
            "hip height unreachable",
            "H_hmin = 0.86 m",
            "at t =",
            "leg length 0.8000 m",
        ],
    );
}

#[test]
fn ground_slopes() {
    check(
        |p| p.ground_slopes = vec![(0.0, 0.0)],
        &["ground_slopes, steps", "1 entries"],
    );
    check(
        |p| p.ground_slopes = vec![(0.0, 0.0), (0.0, 0.1), (0.0, 0.0), (0.0, 0.0)],
        &["`ground_slopes[1].1` = 0.1", "level ground"],
    );
    // Level slopes, one per step, are accepted.
    let mut p = WalkParams::huang1999();
    p.ground_slopes = vec![(0.0, 0.0); p.steps];
    p.validate(&Biped::huang1999()).unwrap();
}

#[test]
fn search_ranges_inside_zero_to_step_length() {
    check(
        |p| p.search.x_sd = (0.0, 0.3),
        &["`search.x_sd.0` = 0", "(0, D_s = 0.5)"],
    );
    check(|p| p.search.x_ed = (0.1, 0.5), &["`search.x_ed.1` = 0.5"]);
    check(
        |p| p.search.x_sd = (0.3, 0.2),
        &["search.x_sd", "min < max"],
    );
}

#[test]
fn search_settings() {
    check(|p| p.search.grid = 1, &["`search.grid` = 1", "[2, 101]"]);
    check(|p| p.search.refine = 5000, &["`search.refine` = 5000"]);
    check(|p| p.search.tolerance = 0.0, &["`search.tolerance` = 0"]);
}

#[test]
fn sample_rate_and_stand() {
    check(|p| p.sample_rate = 1.0, &["`sample_rate` = 1", "Hz"]);
    check(|p| p.stand = -1.0, &["`stand` = -1", "s"]);
}

#[test]
fn plan_with_checks_its_offsets() {
    let b = Biped::huang1999();
    let p = WalkParams::huang1999();
    let msg = plan_with(&b, &p, 0.6, 0.1).unwrap_err().to_string();
    assert!(
        msg.contains("`x_sd` = 0.6") && msg.contains("(0, D_s = 0.5)"),
        "{msg}"
    );
    // Hip offsets beyond the legs' reach: 0.49 m behind the stance ankle at a 0.74 m hip
    // puts it sqrt(0.49^2 + 0.64^2) = 0.806 m from the ankle, beyond the 0.8 m leg.
    match plan_with(&b, &p, 0.49, 0.49) {
        Err(GaitError::Infeasible { time, reason, .. }) => {
            assert!(time > 0.0 && !reason.is_empty(), "{reason}");
        }
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

#[test]
fn no_feasible_candidate() {
    let b = Biped::huang1999();
    let mut p = WalkParams::huang1999();
    p.search.x_sd = (0.47, 0.49);
    p.search.x_ed = (0.47, 0.49);
    let msg = plan(&b, &p).unwrap_err().to_string();
    assert!(
        msg.contains("no feasible (x_sd, x_ed)") && msg.contains("fails at t ="),
        "{msg}"
    );
}

#[test]
fn highest_hip_checks_its_argument() {
    let b = Biped::huang1999();
    let msg = highest_hip(&b, &WalkParams::huang1999(), -0.1)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("`min_knee_bend` = -0.1"), "{msg}");
}

#[test]
fn unknown_fields_and_syntax_errors_have_line_and_column() {
    let text =
        include_str!("../../../fixtures/walks/huang1999.ron").replace("    T_o:", "    T_oo:");
    match WalkParams::from_ron_str(&text) {
        Err(GaitError::Parse {
            line,
            column,
            message,
        }) => {
            assert_eq!(
                line,
                text.lines().position(|l| l.contains("T_oo")).unwrap() + 1
            );
            assert!(column > 0);
            assert!(message.contains("T_oo"), "{message}");
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    let err = WalkParams::from_ron_str("(steps: 4,")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("line 1, column"), "{err}");
}

#[test]
fn defaults_and_round_trip() {
    let text = "(steps: 4, D_s: 0.5, T_c: 0.9, T_d: 0.24, T_o: 0.636, L_ao: 0.5, H_ao: 0.15, \
                q_b: 0.35, q_f: 0.35, H_hmin: 0.74, H_hmax: 0.78)";
    let p = WalkParams::from_ron_str(text).unwrap();
    assert_eq!(p, WalkParams::huang1999());
    let again = WalkParams::from_ron_str(&p.to_ron_string()).unwrap();
    assert_eq!(again, p);
}

#[test]
fn error_is_send_sync_static() {
    fn check<T: Send + Sync + 'static + std::error::Error>() {}
    check::<GaitError>();
}
