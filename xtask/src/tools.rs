//! What the real-service tests share: building the walkspec binary they start, and installing
//! Debian packages they need (chromium; slurm-wlm and munge) with apt-get.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, bail};

/// Builds the `walkspec` binary (dev profile) and returns its path.
pub(crate) fn build_walkspec(root: &Path) -> anyhow::Result<PathBuf> {
    let st = Command::new(env!("CARGO"))
        .args(["build", "--quiet", "-p", "walkspec"])
        .current_dir(root)
        .status()
        .context("cannot run cargo build")?;
    if !st.success() {
        bail!("cargo build -p walkspec failed ({st})");
    }
    Ok(root.join("target/debug/walkspec"))
}

/// Installs Debian `packages` with apt-get (as root); `why` says who needs them, for the
/// error. A fresh machine may have no package lists yet: the lists are updated only when the
/// first try fails.
pub(crate) fn apt_install(packages: &[&str], why: &str) -> anyhow::Result<()> {
    let install = |update: bool| -> anyhow::Result<bool> {
        if update {
            let _ = Command::new("apt-get")
                .args(["update", "-q"])
                .env("DEBIAN_FRONTEND", "noninteractive")
                .status();
        }
        let st = Command::new("apt-get")
            .args(["install", "-y", "-q", "--no-install-recommends"])
            .args(packages)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .with_context(|| format!("cannot run apt-get ({why})"))?;
        Ok(st.success())
    };
    if !install(false)? && !install(true)? {
        bail!(
            "apt-get install {} failed ({why}; needs root and Debian's package sources)",
            packages.join(" ")
        );
    }
    Ok(())
}
