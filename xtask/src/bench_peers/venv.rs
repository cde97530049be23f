//! The peers' virtualenv: whether it can import `pinocchio` and `mujoco` and holds Eigen's
//! headers, and making it (python3 -m venv, pip install of the wheels) when it cannot.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Result, bail};

use super::output;

/// Whether `venv` can import pinocchio and mujoco and holds Eigen's headers.
fn venv_ready(venv: &Path) -> bool {
    let python = venv.join("bin/python");
    if !python.is_file() {
        return false;
    }
    let ok = Command::new(&python)
        .args(["-c", "import pinocchio, mujoco"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    ok && site_packages(venv)
        .map(|s| s.join("cmeel.prefix/include/eigen3").is_dir())
        .unwrap_or(false)
}

fn site_packages(venv: &Path) -> Option<PathBuf> {
    let lib = std::fs::read_dir(venv.join("lib")).ok()?;
    lib.filter_map(|e| e.ok())
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("python3"))
        })
        .map(|p| p.join("site-packages"))
}

/// Makes the virtualenv with the peers' wheels if it is not ready.
pub(super) fn ensure_venv(venv: &Path) -> Result<()> {
    if venv_ready(venv) {
        println!("venv: {} (ready)", venv.display());
        return Ok(());
    }
    output(
        Command::new("python3").arg("--version"),
        "python3 (is Python 3 installed and on PATH?)",
    )?;
    if !venv.join("bin/python").is_file() {
        println!("venv: creating {}", venv.display());
        output(
            Command::new("python3").args(["-m", "venv"]).arg(venv),
            "python3 -m venv (the venv module may need the python3-venv package)",
        )?;
    }
    println!("venv: pip install numpy scipy pin cmeel-eigen mujoco (a few minutes)");
    output(
        Command::new(venv.join("bin/pip")).args([
            "install",
            "-q",
            "numpy",
            "scipy",
            "pin",
            "cmeel-eigen",
            "mujoco",
        ]),
        "pip install of the peers' wheels (network or PyPI problem?)",
    )?;
    if !venv_ready(venv) {
        bail!(
            "the virtualenv {} still cannot import pinocchio and mujoco or lacks Eigen's headers",
            venv.display()
        );
    }
    Ok(())
}
