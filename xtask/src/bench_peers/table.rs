//! The results: medians collected over the rounds ([`Rows`]) and the comparison table
//! printed at the end.

use std::fmt::Write as _;

/// Medians collected over the rounds: `(operation, walkspec [ns or 1/s], peer label, peer
/// value)`, keyed by operation.
#[derive(Default)]
pub(super) struct Rows {
    /// `(key, samples)`.
    values: Vec<(String, Vec<f64>)>,
    notes: Vec<String>,
}

impl Rows {
    pub(super) fn push(&mut self, key: &str, value: f64) {
        match self.values.iter_mut().find(|(k, _)| k == key) {
            Some((_, v)) => v.push(value),
            None => self.values.push((key.to_string(), vec![value])),
        }
    }

    pub(super) fn median(&self, key: &str) -> Option<f64> {
        let (_, v) = self.values.iter().find(|(k, _)| k == key)?;
        let mut s = v.clone();
        s.sort_by(f64::total_cmp);
        Some(s[s.len() / 2])
    }

    pub(super) fn note(&mut self, text: String) {
        if !self.notes.contains(&text) {
            self.notes.push(text);
        }
    }
}

/// One row of the table.
struct Line {
    op: String,
    walkspec: String,
    peer: String,
    ratio: String,
    target: String,
}

/// Formats the table: per-call times [ns] (peer / walkspec = speed-up) and steps per second
/// (walkspec / peer = speed-up).
pub(super) fn table(rows: &Rows) -> String {
    let mut lines = Vec::new();
    // Where Pinocchio has two variants (LOCAL and WORLD conventions), the faster one.
    let ns_pairs: [(&str, &str, &[&str], Option<f64>); 6] = [
        ("rnea", "ws:rnea", &["pin:rnea"], Some(8.0)),
        (
            "aba",
            "ws:aba",
            &["pin:aba (default LOCAL)", "pin:aba (WORLD)"],
            Some(8.0),
        ),
        (
            "nonlinear_effects",
            "ws:nonlinear_effects",
            &["pin:nonLinearEffects"],
            Some(8.0),
        ),
        (
            "crba",
            "ws:crba",
            &["pin:crba (default LOCAL)", "pin:crba (WORLD)"],
            Some(3.0),
        ),
        (
            "center_of_mass",
            "ws:center_of_mass",
            &["pin:centerOfMass(q)"],
            None,
        ),
        (
            "contact_points (fk q, v)",
            "ws:contact_points",
            &["pin:forwardKinematics(q,v,a)"],
            None,
        ),
    ];
    for (op, w, peers, target) in ns_pairs {
        let best = peers
            .iter()
            .filter_map(|p| rows.median(p).map(|v| (*p, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let (Some(wv), Some((p, pv))) = (rows.median(w), best) else {
            continue;
        };
        let ratio = pv / wv;
        lines.push(Line {
            op: op.to_string(),
            walkspec: format!("{wv:.0} ns"),
            peer: format!("{pv:.0} ns ({})", &p[4..]),
            ratio: format!("{ratio:.2}x"),
            target: target.map_or(String::new(), |t| {
                format!(">= {t}x: {}", if ratio >= t { "met" } else { "MISSED" })
            }),
        });
    }
    for mode in ["torque", "motion"] {
        for (kind, peer) in [("Euler", "Euler"), ("RK4", "RK4")] {
            for scenario in ["stand", "drop"] {
                for dt in ["0.0001", "0.001"] {
                    let w = format!("ws:sim {mode} {kind} {scenario} dt={dt}");
                    let p = format!("mj:{peer} {scenario} dt={dt}");
                    let Some(pv) = rows.median(&p) else {
                        continue;
                    };
                    let Some(wv) = rows.median(&w) else {
                        if rows.median(&format!("div:{w}")).is_some() {
                            lines.push(Line {
                                op: format!(
                                    "sim step, {mode}-driven, {kind}, {scenario}, dt {dt} s"
                                ),
                                walkspec: "diverged (see note)".to_string(),
                                peer: format!("{:.0} k/s (MuJoCo {peer})", pv / 1e3),
                                ratio: "-".to_string(),
                                target: "unstable at this dt".to_string(),
                            });
                        }
                        continue;
                    };
                    let acc = rows.median(&format!("acc:{w}"));
                    let ratio = wv / pv;
                    lines.push(Line {
                        op: format!("sim step, {mode}-driven, {kind}, {scenario}, dt {dt} s"),
                        walkspec: match acc {
                            Some(e) => format!("{:.0} k/s (err {e:.1e} m)", wv / 1e3),
                            None => format!("{:.0} k/s", wv / 1e3),
                        },
                        peer: format!("{:.0} k/s (MuJoCo {peer})", pv / 1e3),
                        ratio: format!("{ratio:.2}x"),
                        target: format!(">= 5x: {}", if ratio >= 5.0 { "met" } else { "MISSED" }),
                    });
                }
            }
        }
    }
    if let Some(v) = rows.median("ws:pipeline 6 steps") {
        lines.push(Line {
            op: "pipeline (plan, simulate, specs), 6-step walk".to_string(),
            walkspec: format!("{:.0} ms", v / 1e6),
            peer: "-".to_string(),
            ratio: "-".to_string(),
            target: format!("<= 250 ms: {}", if v <= 250e6 { "met" } else { "MISSED" }),
        });
    }
    if let Some(v) = rows.median("ws:plan default") {
        lines.push(Line {
            op: "plan + search, default walk".to_string(),
            walkspec: format!("{:.2} ms", v / 1e6),
            peer: "-".to_string(),
            ratio: "-".to_string(),
            target: format!("<= 20 ms: {}", if v <= 20e6 { "met" } else { "MISSED" }),
        });
    }
    let w = [
        "operation".len(),
        "walkspec".len(),
        "peer".len(),
        "speed-up".len(),
        "target".len(),
    ];
    let mut w = w;
    for l in &lines {
        w[0] = w[0].max(l.op.len());
        w[1] = w[1].max(l.walkspec.len());
        w[2] = w[2].max(l.peer.len());
        w[3] = w[3].max(l.ratio.len());
        w[4] = w[4].max(l.target.len());
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| {:<a$} | {:>b$} | {:>c$} | {:>d$} | {:<e$} |",
        "operation",
        "walkspec",
        "peer",
        "speed-up",
        "target",
        a = w[0],
        b = w[1],
        c = w[2],
        d = w[3],
        e = w[4]
    );
    let _ = writeln!(
        out,
        "|{}|{}:|{}:|{}:|{}|",
        "-".repeat(w[0] + 2),
        "-".repeat(w[1] + 1),
        "-".repeat(w[2] + 1),
        "-".repeat(w[3] + 1),
        "-".repeat(w[4] + 2)
    );
    for l in &lines {
        let _ = writeln!(
            out,
            "| {:<a$} | {:>b$} | {:>c$} | {:>d$} | {:<e$} |",
            l.op,
            l.walkspec,
            l.peer,
            l.ratio,
            l.target,
            a = w[0],
            b = w[1],
            c = w[2],
            d = w[3],
            e = w[4]
        );
    }
    let _ = writeln!(
        out,
        "\nspeed-up: peer time / walkspec time (per call), walkspec / peer steps per second (simulation);"
    );
    let _ = writeln!(
        out,
        "medians over the rounds; err: largest base-height deviation over a 2 s episode from Dormand-Prince at rtol 1e-10"
    );
    for n in &rows.notes {
        let _ = writeln!(out, "note: {n}");
    }
    let _ = writeln!(
        out,
        "\nevery round ([ns] per call, [1/s] steps, [m] errors; pin: Pinocchio, mj: MuJoCo, ws: walkspec):"
    );
    for (key, values) in &rows.values {
        if key.starts_with("div:") {
            continue;
        }
        let v: Vec<String> = values
            .iter()
            .map(|x| {
                if x.abs() < 1.0 {
                    format!("{x:.3e}")
                } else {
                    format!("{x:.1}")
                }
            })
            .collect();
        let _ = writeln!(out, "  {key}: {}", v.join(" "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_compares_with_the_faster_peer_variant() {
        let mut rows = Rows::default();
        rows.push("ws:aba", 100.0);
        rows.push("pin:aba (default LOCAL)", 1000.0);
        rows.push("pin:aba (WORLD)", 750.0);
        let t = table(&rows);
        let line = t.lines().find(|l| l.starts_with("| aba")).unwrap();
        assert!(line.contains("750 ns (aba (WORLD))"), "{line}");
        assert!(line.contains("7.50x") && line.contains("MISSED"), "{line}");
    }
}
