//! The comparison rules of the golden gate: figure CSVs cell by cell within a tolerance
//! ([`close`]), text files line by line, exactly, each difference named.

use anyhow::Context;

/// Relative tolerance of a numeric CSV cell (see [`close`]).
pub(crate) const REL_TOL: f64 = 1e-9;
/// Absolute floor of the tolerance of a numeric CSV cell (see [`close`]).
pub(crate) const ABS_TOL: f64 = 1e-12;

/// Whether two numbers agree: equal (both NaN counts as equal), or both finite and within
/// `max(ABS_TOL, REL_TOL * max(|a|, |b|))` of each other.
pub(super) fn close(a: f64, b: f64) -> bool {
    if a == b || (a.is_nan() && b.is_nan()) {
        return true;
    }
    if !(a.is_finite() && b.is_finite()) {
        return false;
    }
    (a - b).abs() <= ABS_TOL.max(REL_TOL * a.abs().max(b.abs()))
}

fn records(name: &str, text: &str) -> anyhow::Result<Vec<csv::StringRecord>> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes())
        .records()
        .collect::<Result<_, _>>()
        .with_context(|| format!("{name}: not a valid CSV file"))
}

/// The differences of a fresh CSV from its golden one, one line each (file, line, column,
/// golden and fresh value). `rows`: compare only the first `rows` data rows of the golden
/// file, for a fresh run that kept only those (tests).
pub(crate) fn compare_csv(
    name: &str,
    golden: &str,
    fresh: &str,
    rows: Option<usize>,
) -> anyhow::Result<Vec<String>> {
    let mut golden = records(name, golden)?;
    let fresh = records(name, fresh)?;
    if let Some(n) = rows {
        golden.truncate(n + 1);
    }
    let mut out = Vec::new();
    if golden.len() != fresh.len() {
        out.push(format!(
            "{name}: {} data rows in the golden file, {} in the fresh run",
            golden.len().saturating_sub(1),
            fresh.len().saturating_sub(1)
        ));
    }
    let header = golden.first().cloned().unwrap_or_default();
    for (i, (g, f)) in golden.iter().zip(&fresh).enumerate() {
        if g.len() != f.len() {
            out.push(format!(
                "{name}: line {}: {} cells in the golden file, {} in the fresh run",
                i + 1,
                g.len(),
                f.len()
            ));
        }
        for (c, (gc, fc)) in g.iter().zip(f.iter()).enumerate() {
            let same = match (gc.parse::<f64>(), fc.parse::<f64>()) {
                (Ok(a), Ok(b)) => close(a, b),
                _ => gc == fc,
            };
            if !same {
                out.push(format!(
                    "{name}: line {}, column {} `{}`: golden {gc}, fresh {fc}",
                    i + 1,
                    c + 1,
                    header.get(c).unwrap_or("?")
                ));
            }
        }
    }
    Ok(out)
}

/// The differences of a fresh text file from its golden one, line by line, exactly: each
/// differing line with both versions around its first differing character (at most 20
/// lines, then a count).
pub(super) fn compare_text(name: &str, golden: &str, fresh: &str) -> Vec<String> {
    let g: Vec<&str> = golden.lines().collect();
    let f: Vec<&str> = fresh.lines().collect();
    let mut out = Vec::new();
    if g.len() != f.len() {
        out.push(format!(
            "{name}: {} lines in the golden file, {} in the fresh run",
            g.len(),
            f.len()
        ));
    }
    let mut differing = 0;
    for i in 0..g.len().max(f.len()) {
        let (a, b) = (
            g.get(i).copied().unwrap_or(""),
            f.get(i).copied().unwrap_or(""),
        );
        if a == b {
            continue;
        }
        differing += 1;
        if differing > 20 {
            continue;
        }
        let at = a
            .char_indices()
            .zip(b.chars())
            .find(|((_, x), y)| x != y)
            .map_or(a.len().min(b.len()), |((k, _), _)| k);
        out.push(format!(
            "{name}: line {}, from character {}:\n    golden: {}\n    fresh:  {}",
            i + 1,
            a[..at].chars().count() + 1,
            excerpt(a, at),
            excerpt(b, at)
        ));
    }
    if differing > 20 {
        out.push(format!(
            "{name}: ... and {} more differing lines",
            differing - 20
        ));
    }
    out
}

/// Up to 60 characters of `line` around byte `at` (clamped to a character boundary).
fn excerpt(line: &str, at: usize) -> String {
    let mut at = at.min(line.len());
    while !line.is_char_boundary(at) {
        at -= 1;
    }
    let start = line[..at]
        .char_indices()
        .rev()
        .nth(19)
        .map_or(0, |(k, _)| k);
    let text: String = line[start..].chars().take(60).collect();
    let pre = if start > 0 { "..." } else { "" };
    let post = if line[start..].chars().count() > 60 {
        "..."
    } else {
        ""
    };
    format!("{pre}{text}{post}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerance_is_relative_with_an_absolute_floor() {
        assert!(close(1.0, 1.0 + 5e-10));
        assert!(!close(1.0, 1.0 + 2e-9));
        assert!(close(1e6, 1e6 + 1e-4));
        assert!(close(0.0, 5e-13));
        assert!(!close(0.0, 2e-12));
        assert!(close(f64::NAN, f64::NAN));
        assert!(close(f64::INFINITY, f64::INFINITY));
        assert!(!close(f64::INFINITY, f64::NEG_INFINITY));
    }

    #[test]
    fn csv_differences_name_the_line_column_and_both_values() {
        let golden = "series,x,status\nH_ao,1.0,ok\nH_ao,2.0,ok\n";
        assert!(
            compare_csv("a.csv", golden, golden, None)
                .unwrap()
                .is_empty()
        );
        let near = "series,x,status\nH_ao,1.0000000001,ok\nH_ao,2,ok\n";
        assert!(compare_csv("a.csv", golden, near, None).unwrap().is_empty());
        let far = "series,x,status\nH_ao,1.001,ok\nH_ao,2.0,failed\n";
        let d = compare_csv("a.csv", golden, far, None).unwrap();
        assert_eq!(d.len(), 2, "{d:?}");
        assert_eq!(d[0], "a.csv: line 2, column 2 `x`: golden 1.0, fresh 1.001");
        assert_eq!(
            d[1],
            "a.csv: line 3, column 3 `status`: golden ok, fresh failed"
        );
        let short = "series,x,status\nH_ao,1.0,ok\n";
        assert_eq!(compare_csv("a.csv", golden, short, None).unwrap().len(), 1);
        assert!(
            compare_csv("a.csv", golden, short, Some(1))
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn text_differences_show_both_lines() {
        assert!(compare_text("r.md", "a\nb\n", "a\nb\n").is_empty());
        let d = compare_text("r.md", "a\nknee 1.5 N m\n", "a\nknee 1.6 N m\n");
        assert_eq!(d.len(), 1);
        assert!(
            d[0].starts_with("r.md: line 2, from character 8:"),
            "{}",
            d[0]
        );
        assert!(d[0].contains("golden: knee 1.5 N m") && d[0].contains("fresh:  knee 1.6"));
        assert_eq!(compare_text("r.md", "a\n", "a\nb\n").len(), 2);
    }
}
