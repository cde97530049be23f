//! The exploration's journal: every evaluated batch, kept so that a stopped run (Ctrl-C, a
//! killed cluster task) continues where it stopped and ends with the same files.
//!
//! A batch is stored whole or not at all (written to a temporary file, then renamed), its
//! figures as the bits of each `f64`, so that a batch read back equals the batch computed.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::ExploreError;
use crate::evaluate::Outcome;
use crate::space::N_FIGURES;

/// Where evaluated batches are kept between runs.
pub trait Journal {
    /// The outcomes of batch `key` if it was stored (with `n` outcomes), else `None`.
    fn load(&mut self, key: &str, n: usize) -> Result<Option<Vec<Outcome>>, ExploreError>;
    /// Stores batch `key`.
    fn store(&mut self, key: &str, outcomes: &[Outcome]) -> Result<(), ExploreError>;
}

/// No journal: every batch is evaluated.
#[derive(Debug, Default)]
pub struct NoJournal;

impl Journal for NoJournal {
    fn load(&mut self, _: &str, _: usize) -> Result<Option<Vec<Outcome>>, ExploreError> {
        Ok(None)
    }
    fn store(&mut self, _: &str, _: &[Outcome]) -> Result<(), ExploreError> {
        Ok(())
    }
}

/// The journal as files `DIR/journal/KEY.txt`, each headed by the run's fingerprint (a hash of
/// the space, robot, ground, settings and motors): a journal of another run is an error, not
/// silently mixed in.
#[derive(Debug)]
pub struct DirJournal {
    dir: PathBuf,
    header: String,
}

const MAGIC: &str = "walkspec-explore journal 1";

impl DirJournal {
    /// The journal in `out/journal` for a run of fingerprint `fingerprint` (created when
    /// first stored to).
    pub fn new(out: &Path, fingerprint: u64) -> DirJournal {
        DirJournal {
            dir: out.join("journal"),
            header: format!("{MAGIC} {fingerprint:016x}"),
        }
    }

    fn io(path: &Path, e: std::io::Error) -> ExploreError {
        ExploreError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

impl Journal for DirJournal {
    fn load(&mut self, key: &str, n: usize) -> Result<Option<Vec<Outcome>>, ExploreError> {
        let path = self.dir.join(format!("{key}.txt"));
        let text = match fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(Self::io(&path, e)),
        };
        let bad = |why: &str| ExploreError::Io {
            path: path.display().to_string(),
            message: format!("{why}; delete the directory's journal/ to start afresh"),
        };
        let mut lines = text.lines();
        match lines.next() {
            Some(h) if h == self.header => {}
            Some(h) if h.starts_with(MAGIC) => {
                return Err(bad(
                    "this directory holds an exploration of another space, robot, ground or motor catalogue",
                ));
            }
            _ => return Err(bad("not a walkspec-explore journal")),
        }
        let outcomes = lines
            .map(parse_line)
            .collect::<Option<Vec<Outcome>>>()
            .ok_or_else(|| bad("unreadable line"))?;
        if outcomes.len() != n {
            return Err(bad(&format!("{} outcomes, expected {n}", outcomes.len())));
        }
        Ok(Some(outcomes))
    }

    fn store(&mut self, key: &str, outcomes: &[Outcome]) -> Result<(), ExploreError> {
        fs::create_dir_all(&self.dir).map_err(|e| Self::io(&self.dir, e))?;
        let path = self.dir.join(format!("{key}.txt"));
        let tmp = self
            .dir
            .join(format!(".{key}.txt.tmp-{}", std::process::id()));
        let mut text = String::with_capacity(64 + outcomes.len() * 300);
        text.push_str(&self.header);
        text.push('\n');
        for o in outcomes {
            text.push_str(&format_line(o));
            text.push('\n');
        }
        let write = || -> std::io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()?;
            fs::rename(&tmp, &path)
        };
        write().map_err(|e| Self::io(&path, e))
    }
}

/// `unfit<TAB>bits bits ...<TAB>failure<TAB>not_walked` (`-` when none; text escaped).
fn format_line(o: &Outcome) -> String {
    let bits: Vec<String> = o
        .figures
        .iter()
        .map(|v| format!("{:016x}", v.to_bits()))
        .collect();
    let text = |t: &Option<String>| match t {
        None => "-".to_string(),
        Some(f) => format!(
            "!{}",
            f.replace('\\', "\\\\")
                .replace('\t', "\\t")
                .replace('\n', "\\n")
        ),
    };
    format!(
        "{}\t{}\t{}\t{}",
        o.unfit_kinds,
        bits.join(" "),
        text(&o.failure),
        text(&o.not_walked)
    )
}

fn parse_line(line: &str) -> Option<Outcome> {
    let mut parts = line.splitn(4, '\t');
    let unfit_kinds = parts.next()?.parse().ok()?;
    let bits: Vec<f64> = parts
        .next()?
        .split(' ')
        .map(|b| u64::from_str_radix(b, 16).ok().map(f64::from_bits))
        .collect::<Option<_>>()?;
    let figures: [f64; N_FIGURES] = bits.try_into().ok()?;
    let mut text = || -> Option<Option<String>> {
        match parts.next()? {
            "-" => Some(None),
            f => Some(Some(unescape(f.strip_prefix('!')?))),
        }
    };
    let failure = text()?;
    let not_walked = text()?;
    Some(Outcome {
        figures,
        unfit_kinds,
        failure,
        not_walked,
    })
}

fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            match chars.next() {
                Some('t') => out.push('\t'),
                Some('n') => out.push('\n'),
                Some(other) => out.push(other),
                None => {}
            }
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_round_trip_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let mut j = DirJournal::new(dir.path(), 42);
        let mut a = Outcome::failed("plan: no\tfeasible\ncandidate \\ here");
        a.unfit_kinds = 0;
        let b = Outcome {
            figures: std::array::from_fn(|i| 0.1 * i as f64 + 1e-17 * i as f64),
            unfit_kinds: 3,
            failure: None,
            not_walked: Some("base x deviation 12.0 mm (<= 10.0 mm)".into()),
        };
        assert_eq!(j.load("k", 2).unwrap(), None);
        j.store("k", &[a.clone(), b.clone()]).unwrap();
        let back = j.load("k", 2).unwrap().unwrap();
        assert_eq!(back[1], b);
        assert_eq!(back[0].failure, a.failure);
        assert!(back[0].figures.iter().all(|v| v.is_nan()));
        // Another run's fingerprint is refused.
        let e = DirJournal::new(dir.path(), 43).load("k", 2).unwrap_err();
        assert!(e.to_string().contains("another space"), "{e}");
        // A wrong count is refused.
        assert!(j.load("k", 3).is_err());
    }
}
