//! Integration tests of `walkspec plan` through the real binary: the search summary, the
//! exact trajectory.csv header and contents, and bad walk files.

mod common;

use common::{TRAJECTORY_HEADER, assert_clean_error, exec, put, read_csv, temporaries, walk_text};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

#[test]
fn plan_prints_the_optimum_and_writes_trajectory_csv() {
    let d = tmp();
    let walk = put(d.path(), "walk.ron", walk_text());
    let o = exec(d.path(), &["plan", "--walk", &walk, "--out", "res"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    for needle in [
        "x_sd = ",
        "x_ed = ",
        "candidates tried",
        "steady steps",
        "whole walk",
        "pivot-aware",
        "single support",
        "double support",
    ] {
        assert!(
            o.stdout.contains(needle),
            "missing {needle:?} in:\n{}",
            o.stdout
        );
    }
    let path = d.path().join("res/trajectory.csv");
    assert!(
        o.stdout.contains("wrote res/trajectory.csv"),
        "{}",
        o.stdout
    );
    let (header, rows) = read_csv(&path);
    assert_eq!(header, TRAJECTORY_HEADER);
    assert!(rows.len() > 100, "{} rows", rows.len());
    let mut seen = std::collections::BTreeSet::new();
    let mut last_t = f64::NEG_INFINITY;
    for r in &rows {
        assert_eq!(r.len(), 32, "{r:?}");
        let t: f64 = r[0].parse().expect("t");
        assert!(t > last_t, "time increases");
        last_t = t;
        assert!(
            ["stand", "double", "single_r", "single_l"].contains(&r[1].as_str()),
            "{}",
            r[1]
        );
        seen.insert(r[1].clone());
        for f in &r[2..] {
            let x: f64 = f.parse().unwrap_or_else(|_| panic!("number: {f}"));
            assert!(x.is_finite(), "{f}");
        }
        // Support interval ordered.
        let (lo, hi): (f64, f64) = (r[30].parse().expect("min"), r[31].parse().expect("max"));
        assert!(lo < hi, "{lo} < {hi}");
    }
    assert_eq!(seen.len(), 4, "every phase appears: {seen:?}");
    assert_eq!(rows[0][1], "stand");
    assert!(temporaries(&d.path().join("res")).is_empty());
}

#[test]
fn plan_is_deterministic_and_defaults_to_walkspec_out() {
    let d = tmp();
    let a = exec(d.path(), &["plan"]);
    assert_eq!(a.code, 0, "{}", a.stderr);
    let first = std::fs::read(d.path().join("walkspec-out/trajectory.csv")).expect("written");
    let b = exec(d.path(), &["plan"]);
    assert_eq!(b.code, 0);
    assert_eq!(a.stdout, b.stdout);
    let second = std::fs::read(d.path().join("walkspec-out/trajectory.csv")).expect("written");
    assert_eq!(first, second, "same inputs, same bytes");
}

/// A bad walk: exit 2, one line naming the walk file and `expect`, nothing written.
fn check_bad_walk(text: &str, expect: &str) {
    let d = tmp();
    let walk = put(d.path(), "walk.ron", text);
    let o = exec(d.path(), &["plan", "--walk", &walk]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    let first = o.stderr.lines().next().unwrap_or("");
    assert!(first.contains(&format!("walk file `{walk}`")), "{first}");
    assert!(first.contains(expect), "expected {expect:?} in {first:?}");
    assert!(!d.path().join("walkspec-out").exists());
}

/// The walk with one field's value replaced (the field as written in RON).
fn with(field: &str, value: &str) -> String {
    let text = walk_text();
    let start = text
        .find(&format!("{field}:"))
        .unwrap_or_else(|| panic!("{field} in {text}"));
    let end = start + text[start..].find(',').expect("comma");
    format!("{}{field}: {value}{}", &text[..start], &text[end..])
}

#[test]
fn bad_walk_files_exit_2_naming_the_field() {
    check_bad_walk(&with("T_d", "0.89"), "T_d < T_o < T_c");
    check_bad_walk(&with("T_o", "0.95"), "T_o");
    check_bad_walk(&with("H_hmin", "0.85"), "H_hmin <= H_hmax");
    check_bad_walk(&with("H_hmax", "0.95"), "H_hmax");
    check_bad_walk(&with("steps", "0"), "steps");
    check_bad_walk(&with("D_s", "-0.5"), "D_s");
    check_bad_walk(&with("T_c", "NaN"), "T_c");
    check_bad_walk(&with("steps", "4.5"), "line");
    check_bad_walk(&walk_text().replacen("(", "(stride: 0.4, ", 1), "stride");
    check_bad_walk(&with("H_ao", "0.05"), "H_ao");
    let text = walk_text();
    check_bad_walk(&text[..text.len() / 3], "line");
    check_bad_walk("", "is empty");
}

#[test]
fn hip_out_of_reach_is_bad_input() {
    // A long step with the hip held high: the legs cannot reach at double support.
    let text = with("D_s", "1.2");
    let d = tmp();
    let walk = put(d.path(), "walk.ron", &text);
    let o = exec(d.path(), &["plan", "--walk", &walk]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr.contains(&format!("walk file `{walk}`")),
        "{}",
        o.stderr
    );
}

#[test]
fn a_robot_too_short_for_the_bundled_walk_is_bad_input() {
    let d = tmp();
    let robot = common::fixture("robots/huang1999.ron").replace("length: 0.40", "length: 0.30");
    let r = put(d.path(), "short.ron", robot);
    let o = exec(d.path(), &["plan", "--robot", &r]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert_clean_error(&o.stderr);
    assert!(
        o.stderr
            .contains(&format!("the bundled walk (with robot file `{r}`)")),
        "{}",
        o.stderr
    );
    assert!(o.stderr.contains("H_hmax"), "{}", o.stderr);
}
