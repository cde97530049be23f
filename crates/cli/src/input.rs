//! Reading input files: size limit, directory check, UTF-8 check, and the file name in every
//! message. Validation of the contents lives in the library crates' `from_ron_str`.

use std::fmt::Display;
use std::io::Read;
use std::path::Path;

use crate::error::{CliError, CliResult};

/// [bytes] Largest input file accepted: 10 MiB (every real input is a few kB).
pub(crate) const MAX_INPUT_BYTES: u64 = 10 * 1024 * 1024;

/// Reads a text input file of the given kind (`robot`, `walk`, ...), refusing directories,
/// files larger than [`MAX_INPUT_BYTES`], empty files and non-UTF-8 bytes.
pub(crate) fn read_text(kind: &str, path: &Path) -> CliResult<String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| {
        CliError::input(format!(
            "{kind} file `{shown}` cannot be read: {}",
            io_reason(&e)
        ))
    })?;
    if meta.is_dir() {
        return Err(CliError::input(format!(
            "{kind} file `{shown}` is a directory, not a file"
        )));
    }
    let file = std::fs::File::open(path).map_err(|e| {
        CliError::input(format!(
            "{kind} file `{shown}` cannot be read: {}",
            io_reason(&e)
        ))
    })?;
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| {
            CliError::input(format!(
                "{kind} file `{shown}` cannot be read: {}",
                io_reason(&e)
            ))
        })?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(CliError::input(format!(
            "{kind} file `{shown}` is larger than the limit of {MAX_INPUT_BYTES} bytes (10 MiB)"
        )));
    }
    text_from_bytes(kind, &shown.to_string(), bytes)
}

/// Checks that `bytes` are non-empty UTF-8; the error gives the line and column of the first
/// bad byte.
pub(crate) fn text_from_bytes(kind: &str, shown: &str, bytes: Vec<u8>) -> CliResult<String> {
    let text = match String::from_utf8(bytes) {
        Ok(text) => text,
        Err(e) => {
            let bytes = e.as_bytes();
            let at = e.utf8_error().valid_up_to();
            let before = &bytes[..at];
            let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
            let line_start = before
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |p| p + 1);
            // Valid prefix: count characters, not bytes, for the column.
            let column = 1 + String::from_utf8_lossy(&before[line_start..])
                .chars()
                .count();
            return Err(CliError::input(format!(
                "{kind} file `{shown}` is not valid UTF-8 text: bad byte 0x{:02x} at line {line}, column {column} (byte offset {at})",
                bytes[at]
            )));
        }
    };
    if text.trim().is_empty() {
        return Err(CliError::input(format!(
            "{kind} file `{shown}` is empty: expected a RON document"
        )));
    }
    Ok(text)
}

/// Loads and parses a file: reads it with [`read_text`], then runs the library's parser; any
/// parse or validation error is prefixed with the file's kind and name (exit 2).
pub(crate) fn load<T, E: Display>(
    kind: &str,
    path: &Path,
    parse: impl FnOnce(&str) -> Result<T, E>,
) -> CliResult<T> {
    let text = read_text(kind, path)?;
    parse(&text).map_err(|e| CliError::input(format!("{kind} file `{}`: {e}", path.display())))
}

/// A short reason for an I/O error, without the OS error number.
pub(crate) fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_string(),
        _ => {
            let s = e.to_string();
            match s.find(" (os error") {
                Some(i) => s[..i].to_string(),
                None => s,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(r: CliResult<String>) -> String {
        r.expect_err("should fail").to_string()
    }

    #[test]
    fn bad_utf8_reports_line_and_column() {
        let m = message(text_from_bytes("robot", "r.ron", b"(\n  ab\xffc".to_vec()));
        assert!(m.contains("line 2, column 5"), "{m}");
        assert!(m.contains("0xff"), "{m}");
        assert!(
            m.starts_with("robot file `r.ron` is not valid UTF-8"),
            "{m}"
        );
    }

    #[test]
    fn multibyte_characters_count_as_one_column() {
        let m = message(text_from_bytes(
            "walk",
            "w.ron",
            "é\u{e9}x".bytes().chain([0xc3]).collect(),
        ));
        assert!(m.contains("line 1, column 4"), "{m}");
    }

    #[test]
    fn empty_and_blank_files_are_rejected() {
        for text in ["", "   \n\t\n"] {
            let m = message(text_from_bytes("ground", "g.ron", text.as_bytes().to_vec()));
            assert!(m.contains("is empty"), "{m}");
        }
    }

    #[test]
    fn directories_and_missing_files_are_rejected() {
        let dir = tempfile::tempdir().expect("temp dir");
        let m = message(read_text("robot", dir.path()));
        assert!(m.contains("is a directory"), "{m}");
        let m = message(read_text("robot", &dir.path().join("nope.ron")));
        assert!(m.contains("no such file"), "{m}");
    }

    #[test]
    fn oversized_files_are_rejected() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("big.ron");
        let file = std::fs::File::create(&path).expect("create");
        file.set_len(MAX_INPUT_BYTES + 1).expect("set_len");
        let m = message(read_text("sweep", &path));
        assert!(m.contains("larger than the limit"), "{m}");
        // Exactly at the limit the size is accepted (and the zero bytes are valid UTF-8, but
        // blank-free: NUL is not whitespace, so the text goes on to the parser).
        file.set_len(MAX_INPUT_BYTES).expect("set_len");
        assert!(read_text("sweep", &path).is_ok());
    }
}
