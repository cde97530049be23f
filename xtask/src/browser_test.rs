//! `cargo xtask browser-test`: the explorer of `walkspec serve` in a real browser. Installs
//! Debian's chromium and the npm package playwright-core if absent, starts the real server on
//! a free port, runs `xtask/browser/explorer.mjs` (load the page, move the H_ao slider, compare
//! the displayed knee peak torque with `/api/specs`, no console errors, a screenshot) and
//! stops the server it started.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Instant;

use anyhow::{Context, anyhow, bail};

use crate::flags::BrowserTest;

/// The playwright-core release the script is written against (drives Debian's chromium; no
/// browser download).
const PLAYWRIGHT: &str = "playwright-core@1.65.2";

/// Stops the server when dropped, whatever happened in between.
struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn status(cmd: &mut Command, what: &str) -> anyhow::Result<()> {
    let st = cmd.status().with_context(|| format!("cannot run {what}"))?;
    if !st.success() {
        bail!("{what} failed ({st})");
    }
    Ok(())
}

/// Debian's chromium at `/usr/bin/chromium`, installed with apt-get if absent (as root).
fn ensure_chromium() -> anyhow::Result<String> {
    let path = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".to_string());
    if Path::new(&path).exists() {
        return Ok(path);
    }
    eprintln!("browser-test: installing Debian's chromium (apt-get)");
    crate::tools::apt_install(
        &["chromium"],
        "the browser test drives chromium; or set CHROMIUM to a chromium binary",
    )?;
    if !Path::new(&path).exists() {
        bail!("apt-get installed chromium but {path} is missing");
    }
    Ok(path)
}

/// playwright-core under `dir/node_modules`, installed with npm if absent.
fn ensure_playwright(dir: &Path) -> anyhow::Result<()> {
    if dir
        .join("node_modules/playwright-core/package.json")
        .exists()
    {
        return Ok(());
    }
    eprintln!(
        "browser-test: installing {PLAYWRIGHT} (npm) into {}",
        dir.display()
    );
    status(
        Command::new("npm")
            .args([
                "install",
                "--no-save",
                "--no-audit",
                "--no-fund",
                "--prefix",
            ])
            .arg(dir)
            .arg(PLAYWRIGHT),
        "npm install playwright-core (needs Node.js and npm)",
    )
}

/// Starts `walkspec serve --port 0` and returns it with the URL of its first stdout line.
fn start_server(bin: &Path) -> anyhow::Result<(Server, String)> {
    let mut child = Command::new(bin)
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .with_context(|| format!("cannot start {}", bin.display()))?;
    let stdout = child.stdout.take().ok_or_else(|| anyhow!("no stdout"))?;
    let server = Server(child);
    let mut line = String::new();
    BufReader::new(stdout)
        .read_line(&mut line)
        .context("reading the server's first line")?;
    let url = line
        .trim()
        .rsplit(' ')
        .next()
        .filter(|u| u.starts_with("http://"))
        .ok_or_else(|| anyhow!("the server's first line has no URL: {line:?}"))?
        .to_string();
    Ok((server, url))
}

pub(crate) fn run(root: &Path, opts: &BrowserTest) -> anyhow::Result<()> {
    let started = Instant::now();
    let dir = root.join("target/browser-test");
    std::fs::create_dir_all(&dir)?;
    let chromium = ensure_chromium()?;
    ensure_playwright(&dir)?;
    // The script sits beside its node_modules so that `import "playwright-core"` resolves.
    let script = dir.join("explorer.mjs");
    std::fs::copy(root.join("xtask/browser/explorer.mjs"), &script)?;
    eprintln!("browser-test: building walkspec");
    let bin = crate::tools::build_walkspec(root)?;
    let (server, url) = start_server(&bin)?;
    eprintln!("browser-test: server at {url} (pid {})", server.0.id());
    let shot = opts
        .screenshot
        .clone()
        .unwrap_or_else(|| dir.join("explorer.png"));
    let shot = if shot.is_relative() {
        root.join(shot)
    } else {
        shot
    };
    let result = status(
        Command::new("node")
            .arg(&script)
            .arg(&url)
            .arg(&shot)
            .env("CHROMIUM", &chromium),
        "the browser script",
    );
    drop(server);
    result?;
    eprintln!(
        "browser-test: passed in {:.1} s; screenshot {}",
        started.elapsed().as_secs_f64(),
        shot.display()
    );
    Ok(())
}
