//! The `walkspec` command line (under construction: see docs/cli.md).

fn main() {
    eprintln!("walkspec: the command line is not built yet");
    std::process::exit(1);
}
