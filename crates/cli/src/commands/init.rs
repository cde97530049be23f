//! `walkspec init DIR`: editable copies of the bundled input files.

use std::io::Write;

use crate::args::InitArgs;
use crate::error::{CliError, CliResult};
use crate::output::prepare_dir;

/// The bundled files, as written by `init`: (file name, contents).
pub(crate) const FILES: &[(&str, &str)] = &[
    (
        "robot.ron",
        include_str!("../../../../fixtures/robots/huang1999.ron"),
    ),
    (
        "ground.ron",
        include_str!("../../../../fixtures/ground/huang1999.ron"),
    ),
    ("motors.ron", super::BUNDLED_MOTORS),
];

/// Writes [`FILES`] into the directory; refuses to overwrite any existing file (before writing
/// anything) unless `--force`.
pub(crate) fn run(args: &InitArgs, stdout: &mut dyn Write) -> CliResult<()> {
    prepare_dir(&args.dir)?;
    if !args.force {
        let existing: Vec<String> = FILES
            .iter()
            .map(|(name, _)| args.dir.join(name))
            .filter(|p| p.exists())
            .map(|p| format!("`{}`", p.display()))
            .collect();
        if !existing.is_empty() {
            return Err(CliError::input(format!(
                "refusing to overwrite existing {}: use --force to replace them",
                existing.join(", ")
            )));
        }
    }
    let files = FILES
        .iter()
        .map(|(name, text)| crate::output::OutFile {
            name,
            bytes: text.as_bytes().to_vec(),
        })
        .collect();
    let written = crate::output::write_all(&args.dir, files)
        .map_err(|e| CliError::failed(format!("init failed: {e}")))?;
    for path in written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    Ok(())
}
