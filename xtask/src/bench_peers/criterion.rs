//! walkspec's multibody timings: running the criterion bench `walkspec-dynamics/multibody`
//! and reading the medians of its `estimates.json` (serde_json).

use std::ffi::OsString;
use std::process::Command;

use anyhow::{Context, Result};

use super::table::Rows;
use super::{Paths, REEXEC_ENV, Sizes, output};

/// The criterion benches of `walkspec-dynamics/multibody` whose medians are read.
const MULTIBODY: [&str; 6] = [
    "rnea",
    "nonlinear_effects",
    "crba",
    "aba",
    "center_of_mass",
    "contact_points",
];

pub(super) fn run_walkspec_multibody(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| OsString::from("cargo"));
    output(
        Command::new(cargo)
            .current_dir(&p.root)
            .args([
                "bench",
                "--quiet",
                "-p",
                "walkspec-dynamics",
                "--bench",
                "multibody",
                "--",
                "--warm-up-time",
                s.warm_up,
                "--measurement-time",
                s.measure,
                "--noplot",
            ])
            .env("CRITERION_HOME", &p.criterion)
            .env_remove(REEXEC_ENV),
        "cargo bench -p walkspec-dynamics --bench multibody",
    )?;
    for name in MULTIBODY {
        let file = p
            .criterion
            .join("multibody")
            .join(name)
            .join("new/estimates.json");
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("criterion wrote no {}", file.display()))?;
        let ns =
            criterion_median(&text).with_context(|| format!("no median in {}", file.display()))?;
        rows.push(&format!("ws:{name}"), ns);
    }
    Ok(())
}

/// The median's point estimate [ns] of a criterion `estimates.json`.
fn criterion_median(json: &str) -> Option<f64> {
    /// The part of `estimates.json` read here (criterion writes more).
    #[derive(serde::Deserialize)]
    struct Estimates {
        median: Estimate,
    }
    #[derive(serde::Deserialize)]
    struct Estimate {
        point_estimate: f64,
    }
    serde_json::from_str::<Estimates>(json)
        .ok()
        .map(|e| e.median.point_estimate)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_criterion_median() {
        let est = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0},"point_estimate":1.5,"standard_error":0.1},"median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":100.0,"upper_bound":120.0},"point_estimate":110.25,"standard_error":0.1}}"#;
        assert_eq!(criterion_median(est), Some(110.25));
        assert_eq!(criterion_median("{}"), None);
    }
}
