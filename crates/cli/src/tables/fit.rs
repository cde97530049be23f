//! `fit.csv` and the console tables of `walkspec fit`: per joint kind, the motors that fit
//! both legs (lightest first) with their ratio range and electrical energy per metre, then
//! those that do not with the binding limit.

use walkspec_actuator::{ActuatorError, Motor};
use walkspec_pipeline::KindFit;

use crate::output::{Csv, num};

use super::console::{aligned_table, sig};

/// The header of `fit.csv`.
pub(crate) const FIT_CSV_HEADER: &str =
    "joint,motor,mass,fits,min_ratio,max_ratio,ratio,electrical_energy_per_m,reason";

/// What the energy cell says when the motor lacks its electrical data.
fn missing(e: &ActuatorError) -> String {
    match e {
        ActuatorError::MissingMotorField { field, .. } => format!("no {field}"),
        other => other.to_string(),
    }
}

fn labels(k: &KindFit) -> [&'static str; 2] {
    k.kind.joints().map(|j| j.name())
}

/// `fit.csv`: per joint kind, the fitting motors (lightest first), then the others; empty
/// fields where not applicable.
pub(crate) fn fit_csv(fits: &[KindFit; 3], motors: &[Motor]) -> Vec<u8> {
    let header: Vec<&str> = FIT_CSV_HEADER.split(',').collect();
    let mut csv = Csv::new(&header);
    for k in fits {
        let mass = |i: usize| motors[i].mass.map_or_else(String::new, num);
        for f in &k.fitting {
            let (energy, reason) = match &f.energy_per_m {
                Ok(e) => (num(*e), String::new()),
                Err(e) => (String::new(), missing(e)),
            };
            csv.row(&[
                k.kind.name().to_string(),
                motors[f.motor].name.clone(),
                mass(f.motor),
                "true".into(),
                num(f.fit.min),
                num(f.fit.max),
                num(f.fit.ratio),
                energy,
                reason,
            ]);
        }
        for (i, why) in &k.failing {
            csv.row(&[
                k.kind.name().to_string(),
                motors[*i].name.clone(),
                mass(*i),
                "false".into(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                why.describe(&labels(k)),
            ]);
        }
    }
    csv.finish()
}

/// The console tables: per joint kind, the fitting motors, then the others.
pub(crate) fn fit_table(fits: &[KindFit; 3], motors: &[Motor]) -> String {
    let mut text = String::new();
    for k in fits {
        let [r, l] = labels(k);
        text.push_str(&format!(
            "\n{} ({r} and {l}, one motor each at one ratio):\n",
            k.kind.name()
        ));
        if k.fitting.is_empty() {
            text.push_str("no motor of the catalogue fits\n");
        } else {
            let rows: Vec<Vec<String>> = k
                .fitting
                .iter()
                .map(|f| {
                    let m = &motors[f.motor];
                    vec![
                        m.name.clone(),
                        m.mass.map_or_else(|| "-".to_string(), sig),
                        format!("{} .. {}", sig(f.fit.min), sig(f.fit.max)),
                        sig(f.fit.ratio),
                        match &f.energy_per_m {
                            Ok(e) => sig(*e),
                            Err(e) => format!("- ({})", missing(e)),
                        },
                    ]
                })
                .collect();
            text.push_str(&aligned_table(
                &[
                    "fits",
                    "mass [kg]",
                    "ratio range [-]",
                    "coolest ratio [-]",
                    "electrical [J/m]",
                ],
                &rows,
                &[0],
            ));
        }
        if !k.failing.is_empty() {
            let rows: Vec<Vec<String>> = k
                .failing
                .iter()
                .map(|(i, why)| vec![motors[*i].name.clone(), why.describe(&[r, l])])
                .collect();
            text.push_str(&aligned_table(
                &["does not fit", "binding limit"],
                &rows,
                &[0, 1],
            ));
        }
    }
    text
}
