//! House-rule checks over the workspace's sources, as rust-analyzer's `tidy` does.
//!
//! Run by `cargo xtask tidy` and, so that `cargo test` is the whole gate, by a test below.

use std::fs;
use std::path::{Path, PathBuf};

/// Runs every check and fails with the list of violations.
pub(crate) fn run(root: &Path) -> anyhow::Result<()> {
    let problems = check_tree(root)?;
    if problems.is_empty() {
        println!("tidy: ok");
        Ok(())
    } else {
        anyhow::bail!(
            "tidy found {} problem(s):\n{}",
            problems.len(),
            problems.join("\n")
        )
    }
}

/// Returns one line per violation, `path:line: what`.
fn check_tree(root: &Path) -> anyhow::Result<Vec<String>> {
    let mut files = Vec::new();
    for dir in ["crates", "xtask"] {
        collect_rs(&root.join(dir), &mut files)?;
    }
    files.sort();
    let mut problems = Vec::new();
    for file in &files {
        let text = fs::read_to_string(file)?;
        let rel = file
            .strip_prefix(root)
            .unwrap_or(file)
            .display()
            .to_string();
        problems.extend(check_source(&rel, &text));
    }
    for rel in tracked_files(root)? {
        // Binary files (images, the GIF) are not text: skipped.
        if let Ok(text) = fs::read_to_string(root.join(&rel)) {
            problems.extend(check_paths(&rel, &text));
        }
    }
    Ok(problems)
}

/// The files git tracks, relative to the root.
fn tracked_files(root: &Path) -> anyhow::Result<Vec<String>> {
    let out = std::process::Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(root)
        .output()
        .map_err(|e| anyhow::anyhow!("tidy needs git to list the tracked files: {e}"))?;
    if !out.status.success() {
        anyhow::bail!(
            "`git ls-files` failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .split('\0')
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect())
}

/// Machine-specific absolute paths: a tracked file names files relative to the repository
/// (or `../shared` beside it), never where one machine keeps them. Split so that this file
/// does not flag itself.
const MACHINE_PATHS: [&str; 4] = [
    concat!("/", "work/"),
    concat!("/", "home/"),
    concat!("/", "tmp/"),
    concat!("/", "Users/"),
];

/// The machine paths in one tracked text file: a pattern of [`MACHINE_PATHS`] that starts a
/// path (not preceded by a name character, as in `target/tmp/`).
fn check_paths(path: &str, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    for (i, line) in text.lines().enumerate() {
        for pattern in MACHINE_PATHS {
            let starts_path = line.match_indices(pattern).any(|(at, _)| {
                !line[..at]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || matches!(c, '.' | '_' | '-' | '~'))
            });
            if starts_path {
                problems.push(format!(
                    "{path}:{}: machine-specific absolute path `{pattern}...`: name files \
                     relative to the repository (or `../shared` beside it)",
                    i + 1
                ));
            }
        }
    }
    problems
}

fn collect_rs(dir: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    if !dir.is_dir() {
        return Ok(());
    }
    for entry in fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n == "target") {
                continue;
            }
            collect_rs(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// The checks on one file's text.
fn check_source(path: &str, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    if !text.starts_with("//!") {
        problems.push(format!(
            "{path}:1: file does not open with a `//!` doc comment"
        ));
    }
    // Split the patterns so this file does not flag itself.
    let banned = [concat!("#[", "ignore"), concat!("#[", "should_panic")];
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        for pattern in banned {
            if line.trim_start().starts_with(pattern) {
                problems.push(format!("{path}:{n}: `{pattern}]` is not allowed"));
            }
        }
        if line.ends_with(' ') || line.ends_with('\t') {
            problems.push(format!("{path}:{n}: trailing whitespace"));
        }
        if line.contains('\t') {
            problems.push(format!("{path}:{n}: tab character"));
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workspace_is_tidy() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let problems = check_tree(root).unwrap();
        assert!(
            problems.is_empty(),
            "tidy problems:\n{}",
            problems.join("\n")
        );
    }

    #[test]
    fn flags_each_rule() {
        let bad = format!("fn x() {{}} \n{}]\n", concat!("#[", "ignore"));
        let problems = check_source("a.rs", &bad);
        assert_eq!(problems.len(), 3, "{problems:?}");
        assert!(problems[0].contains("`//!`"));
        assert!(problems.iter().any(|p| p.contains("trailing whitespace")));
        assert!(problems.iter().any(|p| p.contains("not allowed")));
        assert!(check_source("b.rs", "//! Fine.\nfn main() {}\n").is_empty());
    }

    #[test]
    fn flags_machine_paths() {
        let bad = format!(
            "see `{}shared/x`\nok: target{}x, ../shared/x\n",
            MACHINE_PATHS[0], MACHINE_PATHS[2]
        );
        let problems = check_paths("docs/a.md", &bad);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].starts_with("docs/a.md:1: machine-specific absolute path"));
    }
}
