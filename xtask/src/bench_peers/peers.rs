//! The peers' benchmarks: building them through their scripts, running them (through the
//! scripts or, with `--skip-build`, directly) and parsing their printed medians into [`Rows`].

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result, bail};

use super::table::Rows;
use super::{Paths, Sizes, output};

/// Compiles the peers' benchmarks through their scripts (each run for a trivial size).
pub(super) fn build_peers(p: &Paths) -> Result<()> {
    for (tool, what) in [
        ("g++", "Pinocchio's benchmark"),
        ("gcc", "MuJoCo's benchmark"),
    ] {
        output(
            Command::new(tool).arg("--version"),
            &format!("{tool} (needed to compile {what})"),
        )?;
    }
    println!("build: Pinocchio benchmark (about 2 minutes on 2 cores, only when out of date)");
    peer_script(p, "bench_pinocchio.sh", &["1", "1"])?;
    println!("build: MuJoCo benchmark");
    peer_script(p, "bench_mujoco.sh", &["1", "1"])?;
    Ok(())
}

/// Runs a peer script with `VENV` and `OUT_BIN` set, from the project root, through the
/// relative path `../shared/peers` when that is where the peers are.
fn peer_script(p: &Paths, script: &str, args: &[&str]) -> Result<String> {
    let rel = Path::new("../shared/peers");
    let dir = match p.root.join(rel).canonicalize() {
        Ok(d) if d == p.peers => rel.to_path_buf(),
        _ => p.peers.clone(),
    };
    let bin = p.bin.join(script.trim_end_matches(".sh"));
    output(
        Command::new("bash")
            .current_dir(&p.root)
            .arg(dir.join(script))
            .args(args)
            .env("VENV", &p.venv)
            .env("OUT_BIN", bin),
        script,
    )
}

/// Parses `name   median  1234.5 ns ...` lines of the Pinocchio benchmark.
fn parse_pinocchio(text: &str, rows: &mut Rows) -> Result<()> {
    let mut found = 0;
    for line in text.lines() {
        if line.starts_with("pinocchio ") {
            rows.note(line.trim().to_string());
            continue;
        }
        let Some((name, rest)) = line.split_once(" median ") else {
            continue;
        };
        let Some(ns) = rest
            .split_whitespace()
            .next()
            .and_then(|x| x.parse::<f64>().ok())
        else {
            continue;
        };
        rows.push(&format!("pin:{}", name.trim()), ns);
        found += 1;
    }
    if found == 0 {
        bail!("no timing found in the Pinocchio benchmark's output:\n{text}");
    }
    Ok(())
}

/// Parses the MuJoCo benchmark: `Euler stand dt=0.0001 median 155000 steps/s ... BADQACC=0`
/// and `standing, contacts on : mj_forward median 6800 ns/call, mj_inverse median 4200 ...`.
fn parse_mujoco(text: &str, rows: &mut Rows) -> Result<()> {
    let mut found = 0;
    for line in text.lines() {
        if line.starts_with("MuJoCo ") {
            rows.note(line.trim().to_string());
            continue;
        }
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() > 4 && t[2].starts_with("dt=") && t[3] == "median" {
            let sps: f64 = t[4]
                .parse()
                .with_context(|| format!("bad steps/s in MuJoCo's line {line:?}"))?;
            let dt = t[2].trim_start_matches("dt=");
            rows.push(&format!("mj:{} {} dt={dt}", t[0], t[1]), sps);
            if let Some(bad) = line.split("BADQACC=").nth(1)
                && bad.trim() != "0"
            {
                rows.note(format!(
                    "MuJoCo {} {} dt={dt} was unstable (BADQACC={})",
                    t[0],
                    t[1],
                    bad.trim()
                ));
            }
            found += 1;
        } else if let Some((head, rest)) = line.split_once(": mj_forward median ") {
            let contact = if head.contains("contacts on") {
                "contact"
            } else {
                "free"
            };
            let fwd = rest
                .split_whitespace()
                .next()
                .and_then(|x| x.parse::<f64>().ok());
            let inv = rest
                .split_once("mj_inverse median ")
                .and_then(|(_, r)| r.split_whitespace().next())
                .and_then(|x| x.parse::<f64>().ok());
            if let (Some(f), Some(i)) = (fwd, inv) {
                rows.push(&format!("mj:forward {contact}"), f);
                rows.push(&format!("mj:inverse {contact}"), i);
                found += 1;
            }
        }
    }
    if found == 0 {
        bail!("no timing found in the MuJoCo benchmark's output:\n{text}");
    }
    Ok(())
}

pub(super) fn run_pinocchio(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let n = s.pin_calls.to_string();
    let text = if p.direct {
        // --skip-build: run the binary the script built, as the script would.
        output(
            Command::new(p.bin.join("bench_pinocchio")).args([n.as_str(), "1"]),
            "the Pinocchio benchmark",
        )?
    } else {
        peer_script(p, "bench_pinocchio.sh", &[n.as_str(), "1"])?
    };
    parse_pinocchio(&text, rows)
}

pub(super) fn run_mujoco(p: &Paths, s: &Sizes, rows: &mut Rows) -> Result<()> {
    let n = s.mj_steps.to_string();
    let model = p.peers.join("models/biped7.xml");
    let text = if p.direct {
        output(
            Command::new(p.bin.join("bench_mujoco"))
                .arg(&model)
                .args([n.as_str(), "1"]),
            "the MuJoCo benchmark",
        )?
    } else {
        peer_script(p, "bench_mujoco.sh", &[n.as_str(), "1"])?
    };
    parse_mujoco(&text, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_peers_outputs() {
        let pin = "pinocchio 3.4.0, Eigen 3.4.0, N=1000 calls x 1 rounds (median ns/call)\n\
                   rnea                                     median   1300.5 ns   rounds: 1300.5\n\
                   aba (default LOCAL)                      median   2230.0 ns   rounds: 2230.0\n";
        let mj = "MuJoCo 3.3.0, model m.xml: nq=9\n\
                  Euler        stand     dt=0.0001 median     155000 steps/s (6.45 us/step)  rounds: 155000  | end of episode: ncon=4.0 solver_iter=1.0 base_z=0.8 pitch=0.0 BADQACC=0\n\
                  standing, contacts on : mj_forward median 6800 ns/call, mj_inverse median 4200 ns/call (ncon=4) rounds fwd: 6800 inv: 4200\n";
        let mut rows = Rows::default();
        parse_pinocchio(pin, &mut rows).unwrap();
        parse_mujoco(mj, &mut rows).unwrap();
        assert_eq!(rows.median("pin:rnea"), Some(1300.5));
        assert_eq!(rows.median("pin:aba (default LOCAL)"), Some(2230.0));
        assert_eq!(rows.median("mj:Euler stand dt=0.0001"), Some(155000.0));
        assert_eq!(rows.median("mj:forward contact"), Some(6800.0));
        assert_eq!(rows.median("mj:inverse contact"), Some(4200.0));
        assert!(parse_pinocchio("garbage", &mut rows).is_err());
    }
}
