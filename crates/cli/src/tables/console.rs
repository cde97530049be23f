//! Console tables: aligned columns and 4-significant-digit numbers.

/// A number for the console: 4 significant digits, plain notation for 1e-3 <= |x| < 1e6 (the
/// format of walkspec-actuator's messages, which the tables quote).
pub(crate) use walkspec_actuator::sig;

/// Lays out a console table: a header row, a rule, then the rows, columns padded; the first
/// column left-aligned, the others right-aligned.
pub(crate) fn console_table(header: &[&str], rows: &[Vec<String>]) -> String {
    aligned_table(header, rows, &[0])
}

/// As [`console_table`], with the columns listed in `left` left-aligned.
pub(crate) fn aligned_table(header: &[&str], rows: &[Vec<String>], left: &[usize]) -> String {
    let n = header.len();
    let mut width: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &mut dyn Iterator<Item = &str>| -> String {
        let mut s = String::new();
        for (i, c) in cells.enumerate().take(n) {
            let pad = width[i].saturating_sub(c.chars().count());
            if i > 0 {
                s.push_str("  ");
            }
            if left.contains(&i) {
                s.push_str(c);
                s.push_str(&" ".repeat(pad));
            } else {
                s.push_str(&" ".repeat(pad));
                s.push_str(c);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = line(&mut header.iter().copied());
    out.push_str(&"-".repeat(width.iter().sum::<usize>() + 2 * (n - 1)));
    out.push('\n');
    for r in rows {
        out.push_str(&line(&mut r.iter().map(String::as_str)));
    }
    out
}

#[cfg(test)]
mod console_tests {
    use super::*;

    #[test]
    fn sig_keeps_four_digits() {
        assert_eq!(sig(123.456), "123.5");
        assert_eq!(sig(-0.012345), "-0.01235");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(1.5e7), "1.500e7");
        assert_eq!(sig(f64::INFINITY), "inf");
    }

    #[test]
    fn table_aligns_columns() {
        let t = console_table(
            &["joint", "x"],
            &[
                vec!["hip_r".into(), "1.5".into()],
                vec!["k".into(), "10.25".into()],
            ],
        );
        assert_eq!(
            t,
            "joint      x\n------------\nhip_r    1.5\nk      10.25\n"
        );
    }
}
