#!/usr/bin/env python3
"""Regenerates docs/cli.md from crates/cli/scripts/cli.md.in by running the real binary.

A block `<<FILE name>>` ... `<<END>>` writes the file into the working directory and shows
it. Each line `<<RUN args...>>` of the template becomes a fenced block with `$ walkspec args...`
and the command's real stdout and stderr (and its exit status when not 0). Commands run in a
fresh temporary directory shared by the whole document, so later commands see earlier
results. Usage (from the workspace root, after `cargo build -p walkspec --release`):

    python3 crates/cli/scripts/cli_md.py target/release/walkspec
"""
import os
import shlex
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
binary = os.path.abspath(sys.argv[1])
template = open(os.path.join(root, "crates/cli/scripts/cli.md.in")).read()
out = []
with tempfile.TemporaryDirectory() as work:
    lines = iter(template.split("\n"))
    for line in lines:
        if line.startswith("<<FILE ") and line.endswith(">>"):
            name = line[len("<<FILE "):-2]
            body = []
            for l in lines:
                if l == "<<END>>":
                    break
                body.append(l)
            open(os.path.join(work, name), "w").write("\n".join(body) + "\n")
            out.append(f"`{name}`:")
            out.append("")
            out.append("```ron")
            out.extend(body)
            out.append("```")
        elif line.startswith("<<RUN ") and line.endswith(">>"):
            args = line[len("<<RUN "):-2]
            env = dict(os.environ, FIXTURES=os.path.join(root, "fixtures"))
            cmd = [binary] + [os.path.expandvars(a) for a in shlex.split(args)]
            p = subprocess.run(cmd, cwd=work, capture_output=True, text=True, env=env)
            shown = args.replace("$FIXTURES", "fixtures")
            text = p.stdout + p.stderr
            out.append("```text")
            out.append(f"$ walkspec {shown}")
            if text.strip():
                out.append(text.rstrip("\n"))
            if p.returncode != 0:
                out.append(f"$ echo $?\n{p.returncode}")
            out.append("```")
        elif line.startswith("<<SHELL ") and line.endswith(">>"):
            cmd = line[len("<<SHELL "):-2]
            p = subprocess.run(cmd, shell=True, cwd=work, capture_output=True, text=True)
            out.append("```text")
            out.append(f"$ {cmd}")
            text = (p.stdout + p.stderr).rstrip("\n")
            if text:
                out.append(text)
            out.append("```")
        else:
            out.append(line)
open(os.path.join(root, "docs/cli.md"), "w").write("\n".join(out))
