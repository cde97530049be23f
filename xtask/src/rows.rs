//! The figures' data: one [`Row`] per sweep point, and its CSV form.
//!
//! The plots, the report and the CSV files all read these rows, so what is drawn is exactly
//! what is written. Floats are written with Rust's shortest round-trip formatting (`{}`), which
//! depends on the value alone: the files are byte-identical for identical results.

/// The walk parameters written on every row, by their paper names, in column order.
pub(crate) const PARAMS: [&str; 5] = ["H_ao", "H_hmax", "H_hmin", "q_b", "q_f"];
/// The joint kinds, in panel order.
pub(crate) const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];
/// The specification quantities (index 0 of [`Measured::peaks`]).
pub(crate) const QUANTITIES: [&str; 3] = ["torque", "speed", "power"];
/// Units of [`QUANTITIES`].
pub(crate) const UNITS: [&str; 3] = ["N m", "rad/s", "W"];

/// What the pipeline measured at one sweep point.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Measured {
    /// [m] The searched x_sd.
    pub(crate) x_sd: f64,
    /// [m] The searched x_ed.
    pub(crate) x_ed: f64,
    /// [m] ZMP stability margin over the steady steps.
    pub(crate) margin: f64,
    /// `peaks[quantity][joint]`: peak |torque| [N m], |speed| [rad/s], |power| [W] of hip,
    /// knee, ankle over the steady steps, the larger of the two legs.
    pub(crate) peaks: [[f64; 3]; 3],
    /// Where the peaks sit and how well the simulation walked the plan (`None` in tests
    /// that build rows by hand).
    pub(crate) detail: Option<Detail>,
}

/// What a sweep point says beyond its CSV row: where each peak sits and how well the
/// simulated robot walked the plan.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Detail {
    /// `[quantity][joint]`, as [`Measured::peaks`].
    pub(crate) sites: [[walkspec_pipeline::PeakSite; 3]; 3],
    /// [SI] The "did the simulated robot walk the plan" figures, in
    /// [`walkspec_pipeline::WALKED`] order ([`walkspec_pipeline::walked_values`]).
    pub(crate) walked: [f64; 8],
}

/// One sweep point: where it comes from, the walk parameters it used and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    /// Label of the series (curve) it belongs to.
    pub(crate) series: String,
    /// Hip mode: `fixed` or `highest`.
    pub(crate) hip: String,
    /// 0-based index within its series and hip mode.
    pub(crate) point: usize,
    /// The swept parameters of the sweep file (name, value), sorted by name.
    pub(crate) swept: Vec<(String, f64)>,
    /// The values of [`PARAMS`] actually used ([m], [m], [m], [rad], [rad]).
    pub(crate) params: [f64; 5],
    /// The measurements, or why the point failed.
    pub(crate) outcome: Result<Measured, String>,
}

impl Row {
    /// The value of parameter `name` (one of [`PARAMS`]) used at this point.
    pub(crate) fn param(&self, name: &str) -> f64 {
        PARAMS
            .iter()
            .position(|p| *p == name)
            .map_or(f64::NAN, |i| self.params[i])
    }

    /// The value of `name` at this point: the walk parameter used when `name` is one of
    /// [`PARAMS`], else the swept value of that name (the terrain figure's `rise` [m] and
    /// `slope` [rad]), NaN when the row has neither.
    pub(crate) fn value(&self, name: &str) -> f64 {
        if PARAMS.contains(&name) {
            return self.param(name);
        }
        self.swept
            .iter()
            .find(|(n, _)| n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    }

    /// Peak of `quantity` (index into [`QUANTITIES`]) at `joint` (index into [`JOINTS`]),
    /// NaN where the point failed.
    pub(crate) fn peak(&self, quantity: usize, joint: usize) -> f64 {
        self.outcome
            .as_ref()
            .map_or(f64::NAN, |m| m.peaks[quantity][joint])
    }

    /// The group the row is drawn in: series label plus hip mode.
    pub(crate) fn group(&self) -> String {
        format!("{} ({} hip)", self.series, self.hip)
    }
}

/// A float as the CSV writes it: shortest round-trip, empty for NaN.
pub(crate) fn fmt_f64(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

/// The CSV header; `with_hip` adds the `hip` column after `series`, then come the `swept`
/// columns (swept names that are not in [`PARAMS`], each row's value of it or empty).
pub(crate) fn header(with_hip: bool, swept: &[&str]) -> Vec<String> {
    let mut h = vec!["series".to_string()];
    if with_hip {
        h.push("hip".to_string());
    }
    h.extend(swept.iter().map(|s| s.to_string()));
    h.extend(PARAMS.iter().map(|p| p.to_string()));
    h.extend(["x_sd", "x_ed", "margin"].map(String::from));
    for q in QUANTITIES {
        for j in JOINTS {
            h.push(format!("peak_{q}_{j}"));
        }
    }
    h.push("status".to_string());
    h
}

/// The CSV text of `rows` (header first, one line per row, `\n` line ends); columns as
/// [`header`].
pub(crate) fn to_csv(rows: &[Row], with_hip: bool, swept: &[&str]) -> anyhow::Result<String> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(header(with_hip, swept))?;
    for row in rows {
        let mut rec = vec![row.series.clone()];
        if with_hip {
            rec.push(row.hip.clone());
        }
        for name in swept {
            let value = row.swept.iter().find(|(n, _)| n == name).map(|(_, v)| *v);
            rec.push(value.map_or_else(String::new, fmt_f64));
        }
        rec.extend(row.params.iter().map(|&x| fmt_f64(x)));
        match &row.outcome {
            Ok(m) => {
                rec.extend([m.x_sd, m.x_ed, m.margin].map(fmt_f64));
                for q in &m.peaks {
                    rec.extend(q.iter().map(|&x| fmt_f64(x)));
                }
                rec.push("ok".to_string());
            }
            Err(reason) => {
                rec.extend(std::iter::repeat_n(String::new(), 12));
                // One line per row whatever the message.
                rec.push(reason.replace(['\n', '\r'], " "));
            }
        }
        w.write_record(rec)?;
    }
    let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(String::from_utf8(bytes)?)
}

/// A short, fixed-precision label of a value for axes and tables (trailing zeros trimmed).
pub(crate) fn short(x: f64) -> String {
    if !x.is_finite() {
        return "-".to_string();
    }
    let mut s = format!("{x:.3}");
    while s.contains('.') && (s.ends_with('0') || s.ends_with('.')) {
        s.pop();
    }
    if s == "-0" { "0".to_string() } else { s }
}

/// The label of a row on a bar chart: its swept values that vary within its series
/// (`/`-separated; one value when they are all equal, as for q_b = q_f).
pub(crate) fn point_label(row: &Row, varying: &[String]) -> String {
    let mut values: Vec<f64> = row
        .swept
        .iter()
        .filter(|(name, _)| varying.iter().any(|v| v == name))
        .map(|(_, v)| *v)
        .collect();
    if values.is_empty() {
        // Nothing varies (a one-point series): show every swept value.
        values = row.swept.iter().map(|(_, v)| *v).collect();
    }
    if values.windows(2).all(|w| w[0] == w[1]) {
        values.truncate(1);
    }
    values
        .iter()
        .map(|&v| short(v))
        .collect::<Vec<_>>()
        .join("/")
}

/// The swept names whose value differs between the rows (in order of first appearance).
pub(crate) fn varying_names(rows: &[&Row]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for row in rows {
        for (name, _) in &row.swept {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    names.retain(|name| {
        let values: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.swept.iter().find(|(n, _)| n == name).map(|(_, v)| *v))
            .collect();
        values.windows(2).any(|w| w[0] != w[1])
    });
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(series: &str, h_ao: f64, ok: bool) -> Row {
        Row {
            series: series.into(),
            hip: "fixed".into(),
            point: 0,
            swept: vec![("H_ao".into(), h_ao)],
            params: [h_ao, 0.8, 0.78, 0.25, 0.25],
            outcome: if ok {
                Ok(Measured {
                    x_sd: 0.1,
                    x_ed: 0.05,
                    margin: 0.02,
                    peaks: [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.5]],
                    detail: None,
                })
            } else {
                Err("leg, too short".into())
            },
        }
    }

    #[test]
    fn csv_has_the_columns_and_quotes_reasons() {
        let text = to_csv(&[row("a", 0.12, true), row("a", 0.2, false)], false, &[]).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "series,H_ao,H_hmax,H_hmin,q_b,q_f,x_sd,x_ed,margin,peak_torque_hip,\
             peak_torque_knee,peak_torque_ankle,peak_speed_hip,peak_speed_knee,\
             peak_speed_ankle,peak_power_hip,peak_power_knee,peak_power_ankle,status"
        );
        assert_eq!(
            lines[1],
            "a,0.12,0.8,0.78,0.25,0.25,0.1,0.05,0.02,1,2,3,4,5,6,7,8,9.5,ok"
        );
        assert_eq!(
            lines[2],
            "a,0.2,0.8,0.78,0.25,0.25,,,,,,,,,,,,,\"leg, too short\""
        );
        assert_eq!(header(true, &[])[1], "hip");
    }

    #[test]
    fn swept_columns_carry_each_rows_value_or_nothing() {
        let mut stairs = row("stairs", 0.15, true);
        stairs.swept = vec![("rise".into(), 0.03)];
        let mut ramp = row("ramp", 0.15, false);
        ramp.swept = vec![("slope".into(), 0.0436)];
        let text = to_csv(&[stairs.clone(), ramp.clone()], false, &["rise", "slope"]).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("series,rise,slope,H_ao,H_hmax,"),
            "{}",
            lines[0]
        );
        assert!(
            lines[1].starts_with("stairs,0.03,,0.15,0.8,"),
            "{}",
            lines[1]
        );
        assert!(
            lines[2].starts_with("ramp,,0.0436,0.15,0.8,"),
            "{}",
            lines[2]
        );
        assert_eq!(
            lines[1].split(',').count(),
            header(false, &["rise", "slope"]).len()
        );
        // A walk parameter reads the value used, anything else the swept value.
        assert_eq!(stairs.value("H_ao"), 0.15);
        assert_eq!(stairs.value("rise"), 0.03);
        assert!(stairs.value("slope").is_nan() && ramp.value("rise").is_nan());
    }

    #[test]
    fn labels_show_what_varies() {
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(-0.0001), "0");
        let a = row("a", 0.12, true);
        let b = row("a", 0.2, true);
        let names = varying_names(&[&a, &b]);
        assert_eq!(names, vec!["H_ao".to_string()]);
        assert_eq!(point_label(&b, &names), "0.2");
        assert!(varying_names(&[&a, &a]).is_empty());
        assert_eq!(point_label(&a, &[]), "0.12");
        let mut c = row("a", 0.2, true);
        c.swept = vec![("q_b".into(), 0.1), ("q_f".into(), 0.1)];
        let both = ["q_b".to_string(), "q_f".to_string()];
        assert_eq!(point_label(&c, &both), "0.1");
        c.swept[1].1 = 0.3;
        assert_eq!(point_label(&c, &both), "0.1/0.3");
    }
}
