//! The `walkspec` binary: runs [`walkspec::run`] on the process arguments and exits with its
//! status. A panic would be a bug: it is reported in one sentence (no backtrace) with exit 1.

fn main() {
    std::panic::set_hook(Box::new(|info| {
        let payload = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        let first = payload.lines().next().unwrap_or("").trim();
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("walkspec: internal error (a bug, please report it): {first}{place}");
    }));
    let code = std::panic::catch_unwind(|| {
        let stdout = std::io::stdout();
        let stderr = std::io::stderr();
        walkspec::run(std::env::args_os(), &mut stdout.lock(), &mut stderr.lock())
    })
    .unwrap_or(walkspec::EXIT_FAILED);
    std::process::exit(code);
}
