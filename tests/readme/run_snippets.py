#!/usr/bin/python3
"""Runs every code snippet of README.md as written.

usage: run_snippets.py --source SRC --build BUILD [--work DIR]

Each fenced block is run by its language, from a folder that looks like the
repository root (assets/, scripts/, tests/ and build/ linked there, so that
outputs such as out/ land in the work folder, not in the tree):
  yaml     a scenario: `vsnet validate`, then `vsnet run` of the base and of
           every variant, each must reach its goal (exit 0)
  sh       `bash -euo pipefail`; must exit 0
  python   Debian's /usr/bin/python3 with the built module on PYTHONPATH; exit 0
  cpp      compiled (-fsyntax-only) against the built headers
A block whose nearest line above is `<!-- not run: WHY -->` is a fragment or
needs what a test machine does not have; it is listed, not run. Any other
block (one without a language, or in another) is an error, so that a new
snippet cannot go unchecked. Exit 0 when every run snippet passed.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

import yaml

FENCE = re.compile(r"^```([A-Za-z0-9_+-]*)\s*$")
NOT_RUN = re.compile(r"^<!-- not run: (.+) -->$")


def snippets(readme):
    """(line, language, text, not_run_reason) per fenced block."""
    with open(readme) as f:
        lines = f.read().split("\n")
    found, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start, language = i + 1, m.group(1)
        j = i + 1
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        above = next((lines[k].strip() for k in range(i - 1, -1, -1) if lines[k].strip()), "")
        reason = NOT_RUN.match(above)
        found.append((start, language, "\n".join(lines[i + 1:j]) + "\n", reason.group(1) if reason else None))
        i = j + 1
    return found


def workspace(source, build, work):
    """A folder standing in for the repository root, with build/ beside it."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in ("assets", "scripts", "tests", "README.md"):
        os.symlink(os.path.join(source, name), os.path.join(work, name))
    os.symlink(build, os.path.join(work, "build"))
    return work


def run(cmd, cwd, env=None, timeout=600):
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


def check_yaml(line, text, work, vsnet):
    path = os.path.join(work, f"snippet_{line}.yaml")
    with open(path, "w") as f:
        f.write(text)
    rc, out = run([vsnet, "validate", path], work)
    if rc != 0:
        return f"vsnet validate exited {rc}:\n{out}"
    doc = yaml.safe_load(text)
    for variant in ["base"] + list((doc.get("variants") or {}).keys()):
        rc, out = run([vsnet, "run", path, "--variant", variant, "--no-trace",
                       "--out", os.path.join(work, f"out_{line}", variant)], work)
        if rc != 0:
            return f"vsnet run --variant {variant} exited {rc} (not reached):\n{out}"
    return None


def check_sh(line, text, work, env):
    if "xvfb-run" in text and shutil.which("xvfb-run") is None:
        print(f"skip README.md:{line}: no xvfb-run on this machine")
        return None
    rc, out = run(["bash", "-euo", "pipefail", "-c", text], work, env)
    return None if rc == 0 else f"exited {rc}:\n{out}"


def check_python(line, text, work, env):
    path = os.path.join(work, f"snippet_{line}.py")
    with open(path, "w") as f:
        f.write(text)
    rc, out = run(["/usr/bin/python3", path], work, env)
    return None if rc == 0 else f"exited {rc}:\n{out}"


def check_cpp(line, text, work, build):
    path = os.path.join(work, f"snippet_{line}.cpp")
    with open(path, "w") as f:
        f.write(text)
    rc, out = run(["g++", "-std=c++20", "-fsyntax-only", "-I", os.path.join(build, "include"),
                   "-I", "/usr/include/eigen3", path], work)
    return None if rc == 0 else f"does not compile:\n{out}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--source", required=True)
    parser.add_argument("--build", required=True)
    parser.add_argument("--work")
    args = parser.parse_args()
    source, build = os.path.abspath(args.source), os.path.abspath(args.build)
    work = workspace(source, build, os.path.abspath(args.work or os.path.join(build, "test_tmp", "readme")))
    vsnet = os.path.join(work, "build", "vsnet")
    env = dict(os.environ, PYTHONPATH=os.path.join(work, "build", "python"))
    readme = os.path.join(source, "README.md")
    failures = 0
    for line, language, text, reason in snippets(readme):
        where = f"README.md:{line} ({language or 'no language'})"
        if reason:
            print(f"skip {where}: {reason}")
            continue
        if language == "yaml":
            error = check_yaml(line, text, work, vsnet)
        elif language == "sh":
            error = check_sh(line, text, work, env)
        elif language == "python":
            error = check_python(line, text, work, env)
        elif language == "cpp":
            error = check_cpp(line, text, work, build)
        else:
            error = "a block that is not sh, yaml, python or cpp needs <!-- not run: WHY --> above it"
        if error:
            failures += 1
            print(f"FAIL {where}: {error}")
        else:
            print(f"ok   {where}")
    print(f"{failures} snippet(s) failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
