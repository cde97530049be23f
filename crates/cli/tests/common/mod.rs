//! Helpers shared by the integration and fuzz tests: the binary, fixtures, in-process runs
//! and file mutations.
#![allow(dead_code)] // each test file uses a different subset

use std::path::{Path, PathBuf};

/// The `walkspec` binary built for these tests.
pub(crate) fn bin() -> assert_cmd::Command {
    let mut cmd = assert_cmd::Command::new(env!("CARGO_BIN_EXE_walkspec"));
    cmd.env_remove("RUST_BACKTRACE")
        .env_remove("RUST_LIB_BACKTRACE");
    cmd
}

/// The workspace's `fixtures/` directory.
pub(crate) fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// A fixture's text, e.g. `fixture("robots/huang1999.ron")`.
pub(crate) fn fixture(rel: &str) -> String {
    std::fs::read_to_string(fixtures().join(rel)).expect("fixture readable")
}

/// Output of an in-process run: (exit status, stdout, stderr).
pub(crate) struct Outcome {
    pub(crate) code: i32,
    pub(crate) stdout: String,
    pub(crate) stderr: String,
}

/// Runs `walkspec ARGS` in-process through `walkspec::run`.
pub(crate) fn run(args: &[&str]) -> Outcome {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let all: Vec<String> = std::iter::once("walkspec")
        .chain(args.iter().copied())
        .map(String::from)
        .collect();
    let code = walkspec::run(all, &mut out, &mut err);
    Outcome {
        code,
        stdout: String::from_utf8(out).expect("stdout is UTF-8"),
        stderr: String::from_utf8(err).expect("stderr is UTF-8"),
    }
}

/// Checks the shape of an error message: one line starting `walkspec: error: `, no panic or
/// backtrace text.
pub(crate) fn assert_clean_error(stderr: &str) {
    assert!(
        stderr.starts_with("walkspec: error: ") || stderr.starts_with("error: "),
        "message does not start cleanly: {stderr:?}"
    );
    for bad in [
        "panicked",
        "RUST_BACKTRACE",
        "stack backtrace",
        "internal error",
    ] {
        assert!(!stderr.contains(bad), "message shows {bad:?}: {stderr}");
    }
}

/// One edit of a file's bytes. Positions are taken modulo the current length.
#[derive(Debug, Clone)]
pub(crate) enum Mutation {
    /// Delete `len` bytes at `at`.
    Delete { at: usize, len: usize },
    /// Duplicate `len` bytes at `at`.
    Duplicate { at: usize, len: usize },
    /// Replace the byte at `at` with `with`.
    Replace { at: usize, with: u8 },
    /// Insert a token at `at`.
    Insert { at: usize, token: &'static str },
    /// Keep only the first `at` bytes.
    Truncate { at: usize },
    /// Replace the `index`-th number literal with `with`.
    Number { index: usize, with: &'static str },
    /// Delete the `index`-th identifier (a field name, an enum variant).
    DropWord { index: usize },
    /// Swap the `index`-th identifier for another token.
    ReplaceWord { index: usize, with: &'static str },
}

/// Bytes that matter to RON's grammar, for replacements.
pub(crate) const SIGNIFICANT: &[u8] = b"(),:[]{}\"'./-+eE0123456789 \n\t#\\xnNaIif_";

/// Tokens to insert.
pub(crate) const TOKENS: &[&str] = &[
    ",", ":", "(", ")", "[", "]", "\"", "//", "/*", "*/", "x: 1.0,", "Some(", "None", "true", "()",
    "r#\"", "\u{0}", "\u{feff}", "1e999", "-", "..",
];

/// Replacements for number literals: non-finite, huge, tiny, negative, zero, odd syntax.
pub(crate) const NUMBERS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "-1.0",
    "0.0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-320",
    "1e400",
    "0x10",
    "1_000",
    "99999999999999999999999",
    "-5",
    "0",
    "1",
    "2",
    "1000000",
    "0.5",
    "\"1.0\"",
    "()",
    "-1e-9",
    "3.0e-3",
];

/// Replacements for identifiers.
pub(crate) const WORDS: &[&str] = &["unknown_field", "Some", "None", "true", "NaN", "x", ""];

fn spans(
    bytes: &[u8],
    start: impl Fn(u8) -> bool,
    cont: impl Fn(u8) -> bool,
) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let prev_word = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if start(bytes[i]) && !prev_word {
            let s = i;
            i += 1;
            while i < bytes.len() && cont(bytes[i]) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn number_spans(bytes: &[u8]) -> Vec<(usize, usize)> {
    spans(
        bytes,
        |b| b.is_ascii_digit() || b == b'-',
        |b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'-' | b'+' | b'_'),
    )
    .into_iter()
    .filter(|&(s, e)| bytes[s..e].iter().any(u8::is_ascii_digit))
    .collect()
}

fn word_spans(bytes: &[u8]) -> Vec<(usize, usize)> {
    spans(
        bytes,
        |b| b.is_ascii_alphabetic() || b == b'_',
        |b| b.is_ascii_alphanumeric() || b == b'_',
    )
}

fn splice(bytes: &mut Vec<u8>, (s, e): (usize, usize), with: &[u8]) {
    bytes.splice(s..e, with.iter().copied());
}

/// Applies the mutations in order.
pub(crate) fn mutate(text: &str, mutations: &[Mutation]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for m in mutations {
        let n = b.len().max(1);
        match *m {
            Mutation::Delete { at, len } => {
                let s = at % n;
                let e = (s + len).min(b.len());
                if s < e {
                    b.drain(s..e);
                }
            }
            Mutation::Duplicate { at, len } => {
                let s = at % n;
                let e = (s + len).min(b.len());
                if s < e {
                    let copy = b[s..e].to_vec();
                    splice(&mut b, (e, e), &copy);
                }
            }
            Mutation::Replace { at, with } => {
                if !b.is_empty() {
                    b[at % n] = with;
                }
            }
            Mutation::Insert { at, token } => {
                let s = at % (b.len() + 1);
                splice(&mut b, (s, s), token.as_bytes());
            }
            Mutation::Truncate { at } => b.truncate(at % n),
            Mutation::Number { index, with } => {
                let sp = number_spans(&b);
                if !sp.is_empty() {
                    splice(&mut b, sp[index % sp.len()], with.as_bytes());
                }
            }
            Mutation::DropWord { index } => {
                let sp = word_spans(&b);
                if !sp.is_empty() {
                    splice(&mut b, sp[index % sp.len()], b"");
                }
            }
            Mutation::ReplaceWord { index, with } => {
                let sp = word_spans(&b);
                if !sp.is_empty() {
                    splice(&mut b, sp[index % sp.len()], with.as_bytes());
                }
            }
        }
    }
    b
}

/// A proptest strategy for one mutation.
pub(crate) fn mutation() -> impl proptest::strategy::Strategy<Value = Mutation> {
    use proptest::prelude::*;
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        (any::<usize>(), proptest::sample::select(SIGNIFICANT))
            .prop_map(|(at, with)| Mutation::Replace { at, with }),
        (any::<usize>(), any::<u8>()).prop_map(|(at, with)| Mutation::Replace { at, with }),
        (any::<usize>(), proptest::sample::select(TOKENS))
            .prop_map(|(at, token)| Mutation::Insert { at, token }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), proptest::sample::select(NUMBERS))
            .prop_map(|(index, with)| Mutation::Number { index, with }),
        (any::<usize>(), proptest::sample::select(NUMBERS))
            .prop_map(|(index, with)| Mutation::Number { index, with }),
        any::<usize>().prop_map(|index| Mutation::DropWord { index }),
        (any::<usize>(), proptest::sample::select(WORDS))
            .prop_map(|(index, with)| Mutation::ReplaceWord { index, with }),
    ]
}

/// A proptest strategy for 1 to 3 mutations.
pub(crate) fn mutations() -> impl proptest::strategy::Strategy<Value = Vec<Mutation>> {
    proptest::collection::vec(mutation(), 1..4)
}

/// Runs the binary with `args` in `cwd`: (exit status, stdout, stderr).
pub(crate) fn exec(cwd: &Path, args: &[&str]) -> Outcome {
    let out = bin()
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("binary runs");
    Outcome {
        code: out.status.code().expect("exited, not killed"),
        stdout: String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        stderr: String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    }
}

/// Writes `bytes` to `dir/name` and returns the path as a string.
pub(crate) fn put(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> String {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write test file");
    p.to_str().expect("UTF-8 path").to_string()
}

/// The bundled walk as RON text (`WalkParams::huang1999()`, 4 steps: the shortest walk
/// allowed, so tests stay quick).
pub(crate) fn walk_text() -> String {
    walkspec_gait::WalkParams::huang1999().to_ron_string()
}

/// Reads a CSV file into its header and rows of fields.
pub(crate) fn read_csv(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("CSV readable");
    let mut lines = text.lines();
    let header = lines.next().expect("header").to_string();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// The exact header of `trajectory.csv`.
pub(crate) const TRAJECTORY_HEADER: &str = "t,phase,x_b,z_b,phi_b,hip_r,knee_r,ankle_r,hip_l,knee_l,ankle_l,v_x_b,v_z_b,v_phi_b,v_hip_r,v_knee_r,v_ankle_r,v_hip_l,v_knee_l,v_ankle_l,a_x_b,a_z_b,a_phi_b,a_hip_r,a_knee_r,a_ankle_r,a_hip_l,a_knee_l,a_ankle_l,zmp_x,support_min,support_max";

/// The exact header of `simulation.csv`.
pub(crate) const SIMULATION_HEADER: &str = "t,x_b,z_b,phi_b,hip_r,knee_r,ankle_r,hip_l,knee_l,ankle_l,v_x_b,v_z_b,v_phi_b,v_hip_r,v_knee_r,v_ankle_r,v_hip_l,v_knee_l,v_ankle_l,a_x_b,a_z_b,a_phi_b,a_hip_r,a_knee_r,a_ankle_r,a_hip_l,a_knee_l,a_ankle_l,tau_hip_r,tau_knee_r,tau_ankle_r,tau_hip_l,tau_knee_l,tau_ankle_l,fx_heel_r,fz_heel_r,fx_toe_r,fz_toe_r,fx_heel_l,fz_heel_l,fx_toe_l,fz_toe_l,cop_x";

/// The exact header of `specs.csv`.
pub(crate) const SPECS_HEADER: &str =
    "joint,peak_torque,peak_speed,peak_power,rms_torque,positive_work,negative_work";

/// Names of the files in `dir` that look like temporaries of an interrupted write.
pub(crate) fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|it| {
            it.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.contains(".tmp-"))
                .collect()
        })
        .unwrap_or_default()
}
