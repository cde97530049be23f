//! `docs/cli.md` is generated: this test renders `tests/cli.md.in` by running every command it
//! names with the built binary, in one fresh temporary directory (later commands see earlier
//! results), and asserts the page equals `docs/cli.md`. `WALKSPEC_BLESS=1` rewrites the page.
//!
//! Template lines (the rest is copied as it is):
//! - `<<RUN args...>>`: a `text` block with `$ walkspec args...`, the command's stdout then
//!   stderr, and `$ echo $?` with its status when not 0;
//! - `<<FILE name>>` ... `<<END>>`: writes the lines between into `name` and shows them as a
//!   `ron` block;
//! - `<<SHELL command>>`: runs `sh -c command` and shows it with its output (`sed`, `cut`,
//!   `cat` on the files of the directory);
//! - `<<FIXTURE path>>`: copies `fixtures/path` into the directory and shows it as
//!   `$ cp fixtures/path .`.
//!
//! No documented command prints a wall time, so the page is deterministic.

mod common;

use std::path::Path;
use std::process::Command;

/// The status and output of a command, stdout first.
fn shown(out: &std::process::Output) -> String {
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    text
}

/// Renders the template in `work`; `root` is the workspace root.
fn render(template: &str, work: &Path, root: &Path) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut lines = template.split('\n');
    while let Some(line) = lines.next() {
        if let Some(name) = line
            .strip_prefix("<<FILE ")
            .and_then(|l| l.strip_suffix(">>"))
        {
            let body: Vec<&str> = lines.by_ref().take_while(|l| *l != "<<END>>").collect();
            std::fs::write(work.join(name), body.join("\n") + "\n").unwrap();
            out.push(format!("`{name}`:"));
            out.push(String::new());
            out.push("```ron".into());
            out.extend(body.iter().map(|l| l.to_string()));
            out.push("```".into());
        } else if let Some(args) = line
            .strip_prefix("<<RUN ")
            .and_then(|l| l.strip_suffix(">>"))
        {
            let o = common::bin()
                .args(args.split_whitespace())
                .current_dir(work)
                .output()
                .unwrap();
            out.push("```text".into());
            out.push(format!("$ walkspec {args}"));
            let text = shown(&o);
            if !text.trim().is_empty() {
                out.push(text.trim_end_matches('\n').to_string());
            }
            let code = o.status.code().expect("exited, not killed");
            if code != 0 {
                out.push(format!("$ echo $?\n{code}"));
            }
            out.push("```".into());
        } else if let Some(rel) = line
            .strip_prefix("<<FIXTURE ")
            .and_then(|l| l.strip_suffix(">>"))
        {
            let from = root.join("fixtures").join(rel);
            let name = Path::new(rel).file_name().unwrap();
            std::fs::copy(&from, work.join(name)).unwrap();
            out.push("```text".into());
            out.push(format!("$ cp fixtures/{rel} ."));
            out.push("```".into());
        } else if let Some(cmd) = line
            .strip_prefix("<<SHELL ")
            .and_then(|l| l.strip_suffix(">>"))
        {
            let o = Command::new("sh")
                .args(["-c", cmd])
                .current_dir(work)
                .output()
                .unwrap();
            assert!(o.status.success(), "`{cmd}` failed: {}", shown(&o));
            out.push("```text".into());
            out.push(format!("$ {cmd}"));
            let text = shown(&o);
            let text = text.trim_end_matches('\n');
            if !text.is_empty() {
                out.push(text.to_string());
            }
            out.push("```".into());
        } else {
            out.push(line.to_string());
        }
    }
    out.join("\n")
}

#[test]
fn docs_cli_md_is_the_output_of_its_commands() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let template = std::fs::read_to_string(root.join("crates/cli/tests/cli.md.in")).unwrap();
    let work = tempfile::tempdir().unwrap();
    let page = render(&template, work.path(), &root);
    let path = root.join("docs/cli.md");
    if std::env::var_os("WALKSPEC_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &page).unwrap();
        return;
    }
    let current = std::fs::read_to_string(&path).unwrap();
    if current != page {
        let (a, b): (Vec<&str>, Vec<&str>) = (current.lines().collect(), page.lines().collect());
        let diffs: Vec<String> = (0..a.len().max(b.len()))
            .filter(|&i| a.get(i) != b.get(i))
            .take(10)
            .map(|i| {
                format!(
                    "line {}:\n  docs/cli.md: {}\n  rendered:    {}",
                    i + 1,
                    a.get(i).unwrap_or(&"(none)"),
                    b.get(i).unwrap_or(&"(none)")
                )
            })
            .collect();
        panic!(
            "docs/cli.md differs from what its commands print (regenerate with \
             `WALKSPEC_BLESS=1 cargo test -p walkspec --test docs_cli`):\n{}",
            diffs.join("\n")
        );
    }
}
