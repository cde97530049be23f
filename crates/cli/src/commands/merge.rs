//! `walkspec merge DIR`: the shard files of a sharded sweep (`sweep --shard K/N`) combined
//! into DIR/sweep.csv, byte for byte the file of the one-machine run. Each shard's rows are
//! taken as they were written (raw record bytes), in row-index order under the shared header.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use crate::args::MergeArgs;
use crate::commands::sweep::{SHARDS, failed_points};
use crate::error::{CliError, CliResult};
use crate::output::{OutFile, write_all};

/// One shard file: its header bytes and its records as `(row index, raw bytes)`.
struct ShardFile {
    header: Vec<u8>,
    rows: Vec<(usize, Vec<u8>)>,
    failed: usize,
}

/// `(K, N)` of a file name `PREFIXK-of-NSUFFIX` (`sweep.2-of-4.csv`, `explore.2-of-4.done`).
pub(crate) fn shard_of(name: &str, prefix: &str, suffix: &str) -> Option<(usize, usize)> {
    let middle = name.strip_prefix(prefix)?.strip_suffix(suffix)?;
    let (k, n) = middle.split_once("-of-")?;
    let (k, n) = (k.parse().ok()?, n.parse().ok()?);
    (k >= 1 && k <= n).then_some((k, n))
}

/// Reads one shard file, keeping every record's bytes exactly.
fn read_shard(path: &Path) -> CliResult<ShardFile> {
    let shown = path.display();
    let bytes = std::fs::read(path)
        .map_err(|e| CliError::input(format!("cannot read shard `{shown}`: {e}")))?;
    let bad = |why: String| CliError::input(format!("shard `{shown}` is not a sweep shard: {why}"));
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(bytes.as_slice());
    let status_col = reader
        .headers()
        .map_err(|e| bad(e.to_string()))?
        .iter()
        .position(|h| h == "status")
        .ok_or_else(|| bad("no `status` column".into()))?;
    let mut starts = Vec::new();
    let mut indices = Vec::new();
    let mut failed = 0;
    let mut record = csv::ByteRecord::new();
    loop {
        let start = reader.position().byte() as usize;
        match reader.read_byte_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(bad(e.to_string())),
        }
        let index = std::str::from_utf8(&record[0])
            .ok()
            .and_then(|t| t.parse::<usize>().ok())
            .ok_or_else(|| bad(format!("row at byte {start} has no row index")))?;
        if record.get(status_col) == Some(b"failed".as_slice()) {
            failed += 1;
        }
        starts.push(start);
        indices.push(index);
    }
    let header_end = starts.first().copied().unwrap_or(bytes.len());
    let mut rows = Vec::with_capacity(starts.len());
    for (k, &start) in starts.iter().enumerate() {
        let end = starts.get(k + 1).copied().unwrap_or(bytes.len());
        rows.push((indices[k], bytes[start..end].to_vec()));
    }
    Ok(ShardFile {
        header: bytes[..header_end].to_vec(),
        rows,
        failed,
    })
}

/// Runs the command.
pub(crate) fn run(args: &MergeArgs, stdout: &mut dyn Write) -> CliResult<()> {
    if args
        .dir
        .join(crate::commands::explore::INPUTS_FILE)
        .exists()
    {
        return crate::commands::explore::merge(&args.dir, stdout);
    }
    let dir = args.dir.join(SHARDS);
    let shown = dir.display();
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        CliError::input(format!(
            "cannot read `{shown}`: {e} (run `walkspec sweep --shard K/N --out {}` first)",
            args.dir.display()
        ))
    })?;
    // Shard number -> file, per shard count (files of another count are another run).
    let mut found: BTreeMap<usize, BTreeMap<usize, std::path::PathBuf>> = BTreeMap::new();
    for entry in entries.flatten() {
        let name = entry.file_name();
        if let Some((k, n)) = name.to_str().and_then(|n| shard_of(n, "sweep.", ".csv")) {
            found.entry(n).or_default().insert(k, entry.path());
        }
    }
    let (count, files) = match found.len() {
        0 => {
            return Err(CliError::failed(format!(
                "no shard files (`sweep.K-of-N.csv`) in `{shown}`"
            )));
        }
        1 => found.into_iter().next().unwrap_or_default(),
        _ => {
            let counts: Vec<String> = found.keys().map(|n| n.to_string()).collect();
            return Err(CliError::input(format!(
                "`{shown}` holds shards of runs with different shard counts ({}): keep one run's files",
                counts.join(", ")
            )));
        }
    };
    let missing: Vec<String> = (1..=count)
        .filter(|k| !files.contains_key(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        let submit = args.dir.join("submit.sh");
        let rerun = if submit.exists() {
            format!("`bash {} --missing` reruns them", submit.display())
        } else {
            format!("rerun them with `walkspec sweep --shard K/{count}`")
        };
        return Err(CliError::failed(format!(
            "missing shards {} of {count} in `{shown}` ({rerun})",
            missing.join(", ")
        )));
    }
    let mut header: Option<Vec<u8>> = None;
    let mut rows: BTreeMap<usize, Vec<u8>> = BTreeMap::new();
    let mut failed = 0;
    for (k, path) in &files {
        let shard = read_shard(path)?;
        match &header {
            None => header = Some(shard.header.clone()),
            Some(h) if *h != shard.header => {
                return Err(CliError::input(format!(
                    "shard {k} (`{}`) has another header than shard 1: the shards come from different sweeps",
                    path.display()
                )));
            }
            Some(_) => {}
        }
        failed += shard.failed;
        for (index, bytes) in shard.rows {
            if index % count != k - 1 || rows.insert(index, bytes).is_some() {
                return Err(CliError::input(format!(
                    "shard {k} (`{}`) holds row {index}, which is not one of its rows",
                    path.display()
                )));
            }
        }
    }
    // Every row of the sweep, once: 0, 1, ..., n - 1.
    if let Some((expected, _)) = rows.keys().enumerate().find(|(i, index)| i != *index) {
        return Err(CliError::input(format!(
            "the shards lack row {expected}: they do not come from one complete run"
        )));
    }
    let mut bytes = header.unwrap_or_default();
    let total = rows.len();
    for row in rows.into_values() {
        bytes.extend_from_slice(&row);
    }
    let written = write_all(
        &args.dir,
        vec![OutFile {
            name: "sweep.csv".into(),
            bytes,
        }],
    )?;
    let _ = writeln!(
        stdout,
        "merged {count} shards: {total} points, {} ok, {failed} failed",
        total - failed
    );
    for path in &written {
        let _ = writeln!(stdout, "wrote {}", path.display());
    }
    if failed > 0 {
        return Err(CliError::failed(failed_points(failed, total)));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_names() {
        let of = |n| shard_of(n, "sweep.", ".csv");
        assert_eq!(of("sweep.2-of-4.csv"), Some((2, 4)));
        assert_eq!(of("sweep.5-of-4.csv"), None);
        assert_eq!(of("sweep.0-of-4.csv"), None);
        assert_eq!(of(".sweep.2-of-4.csv.tmp-12"), None);
        assert_eq!(of("sweep.csv"), None);
        assert_eq!(
            shard_of("explore.3-of-4.done", "explore.", ".done"),
            Some((3, 4))
        );
    }
}
