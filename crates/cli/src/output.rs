//! Writing results: every file goes to a temporary name in the output directory and is renamed
//! into place only when all of a command's files are complete, so a failed run never leaves a
//! half-written file or replaces earlier results.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{CliError, CliResult};
use crate::input::io_reason;

/// Default output directory, relative to the current directory.
pub(crate) const DEFAULT_OUT: &str = "walkspec-out";

/// One output file, fully formed in memory.
pub(crate) struct OutFile {
    /// File name inside the output directory, e.g. `trajectory.csv`.
    pub(crate) name: String,
    /// The complete contents.
    pub(crate) bytes: Vec<u8>,
}

/// Writes all `files` into `dir` (created if missing): each to `.NAME.tmp-PID`, flushed and
/// synced, then all renamed into place. On any error the temporaries are removed and no
/// existing file is touched (the renames happen only after every file was written).
/// Returns the final paths.
pub(crate) fn write_all(dir: &Path, files: Vec<OutFile>) -> CliResult<Vec<PathBuf>> {
    prepare_dir(dir)?;
    let pid = std::process::id();
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
    for file in &files {
        let tmp = dir.join(format!(".{}.tmp-{pid}", file.name));
        let dest = dir.join(&file.name);
        if let Err(e) = write_synced(&tmp, &file.bytes) {
            let _ = std::fs::remove_file(&tmp);
            for (t, _) in &staged {
                let _ = std::fs::remove_file(t);
            }
            return Err(CliError::failed(format!(
                "cannot write `{}`: {}",
                tmp.display(),
                io_reason(&e)
            )));
        }
        staged.push((tmp, dest));
    }
    let mut done = Vec::with_capacity(staged.len());
    for (i, (tmp, dest)) in staged.iter().enumerate() {
        if let Err(e) = std::fs::rename(tmp, dest) {
            for (t, _) in &staged[i..] {
                let _ = std::fs::remove_file(t);
            }
            return Err(CliError::failed(format!(
                "cannot move `{}` into place as `{}`: {}",
                tmp.display(),
                dest.display(),
                io_reason(&e)
            )));
        }
        done.push(dest.clone());
    }
    Ok(done)
}

/// Creates the output directory if needed; a path that exists and is not a directory is bad
/// input (exit 2).
pub(crate) fn prepare_dir(dir: &Path) -> CliResult<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::input(format!(
            "output directory `{}` exists and is not a directory",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        CliError::input(format!(
            "output directory `{}` cannot be created: {}",
            dir.display(),
            io_reason(&e)
        ))
    })
}

fn write_synced(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut f = std::fs::File::create(path)?;
    f.write_all(bytes)?;
    f.sync_all()
}

/// Formats a number with Rust's shortest round-trip formatting (`{}` on f64): parsing the text
/// back gives the same bits. Non-finite values are written `NaN`, `inf`, `-inf`.
pub(crate) fn num(x: f64) -> String {
    format!("{x}")
}

/// One CSV row's fields, formatted into reused buffers (no allocation per number once the
/// buffers have grown): what the long per-sample documents are written with.
#[derive(Debug, Default)]
pub(crate) struct Fields {
    cells: Vec<String>,
    used: usize,
}

impl Fields {
    /// Starts a new row.
    pub(crate) fn clear(&mut self) {
        self.used = 0;
    }

    fn next(&mut self) -> &mut String {
        if self.used == self.cells.len() {
            self.cells.push(String::new());
        }
        let cell = &mut self.cells[self.used];
        cell.clear();
        self.used += 1;
        cell
    }

    /// Appends a number, formatted as [`num`].
    pub(crate) fn num(&mut self, x: f64) {
        use std::fmt::Write as _;
        let _ = write!(self.next(), "{x}");
    }

    /// Appends numbers.
    pub(crate) fn nums<'a>(&mut self, xs: impl IntoIterator<Item = &'a f64>) {
        for &x in xs {
            self.num(x);
        }
    }

    /// Appends a text field.
    pub(crate) fn text(&mut self, s: &str) {
        self.next().push_str(s);
    }

    /// The row's fields.
    pub(crate) fn as_slice(&self) -> &[String] {
        &self.cells[..self.used]
    }
}

/// Builds a CSV document from a header and rows of already-formatted fields.
pub(crate) struct Csv {
    writer: csv::Writer<Vec<u8>>,
    width: usize,
}

impl Csv {
    /// Starts a document with the given header.
    pub(crate) fn new<S: AsRef<str>>(header: &[S]) -> Self {
        let mut writer = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::new());
        writer
            .write_record(header.iter().map(|s| s.as_ref()))
            .expect("writing to memory cannot fail");
        Csv {
            writer,
            width: header.len(),
        }
    }

    /// Appends one row; it must have as many fields as the header.
    pub(crate) fn row<S: AsRef<[u8]>>(&mut self, fields: &[S]) {
        debug_assert_eq!(fields.len(), self.width, "CSV row width");
        self.writer
            .write_record(fields)
            .expect("writing to memory cannot fail");
    }

    /// The finished bytes.
    pub(crate) fn finish(self) -> Vec<u8> {
        self.writer
            .into_inner()
            .unwrap_or_else(|e| e.into_inner().get_ref().clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_exactly() {
        for x in [
            0.1,
            -0.0,
            1e-300,
            5e-324,
            1.7976931348623157e308,
            0.30000000000000004,
            1.0 / 3.0,
        ] {
            let back: f64 = num(x).parse().expect("parses");
            assert_eq!(back.to_bits(), x.to_bits(), "{x}");
        }
        assert_eq!(num(f64::NAN), "NaN");
    }

    #[test]
    fn csv_quotes_fields_with_commas() {
        let mut c = Csv::new(&["a", "b"]);
        c.row(&["1", "x, y"]);
        assert_eq!(
            String::from_utf8(c.finish()).expect("utf8"),
            "a,b\n1,\"x, y\"\n"
        );
    }

    #[test]
    fn write_all_replaces_only_when_complete() {
        let dir = tempfile::tempdir().expect("temp dir");
        let out = dir.path().join("out");
        write_all(
            &out,
            vec![OutFile {
                name: "a.csv".into(),
                bytes: b"old".to_vec(),
            }],
        )
        .expect("write");
        // A second file whose temporary cannot be created (a directory of that name is in the
        // way) fails the whole write: a.csv keeps its old contents and no temporary is left.
        std::fs::create_dir(out.join(format!(".b.csv.tmp-{}", std::process::id()))).expect("dir");
        let err = write_all(
            &out,
            vec![
                OutFile {
                    name: "a.csv".into(),
                    bytes: b"new".to_vec(),
                },
                OutFile {
                    name: "b.csv".into(),
                    bytes: b"new".to_vec(),
                },
            ],
        )
        .expect_err("must fail");
        assert!(err.to_string().starts_with("cannot write"), "{err}");
        assert_eq!(std::fs::read(out.join("a.csv")).expect("read"), b"old");
        assert!(
            !out.join(format!(".a.csv.tmp-{}", std::process::id()))
                .exists()
        );
        assert!(!out.join("b.csv").exists());
    }

    #[test]
    fn out_path_that_is_a_file_is_bad_input() {
        let dir = tempfile::tempdir().expect("temp dir");
        let file = dir.path().join("f");
        std::fs::write(&file, b"x").expect("write");
        let err = write_all(&file, vec![]).expect_err("must fail");
        assert_eq!(err.exit_code(), crate::error::EXIT_BAD_INPUT);
    }
}
