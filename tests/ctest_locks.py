#!/usr/bin/python3
"""Every CTest test that builds or installs the build tree holds its lock.

usage: ctest_locks.py CTEST BUILD_DIR

`ctest -j2` runs tests two at a time; two that build the same tree at once
(or one that installs it while another builds it) race on its files, and
scripts_run_quiet's "no-op build prints nothing" fails. Such a test is one
whose command runs scripts/run or scripts/test, `cmake --build` or
`--install`, or the README's snippets (which include ./scripts/run); each
must carry RESOURCE_LOCK vsnet_build_tree or RUN_SERIAL. Exit 1 naming the
ones that do not.
"""
import json
import subprocess
import sys

BUILDS = ("scripts/run", "scripts/test", "--build", "--install", "run_snippets.py", "run_installed.cmake")


def main():
    ctest, build = sys.argv[1], sys.argv[2]
    listing = subprocess.run([ctest, "--show-only=json-v1"], cwd=build, capture_output=True, text=True, check=True)
    missing, builders = [], 0
    for test in json.loads(listing.stdout)["tests"]:
        command = " ".join(test.get("command", []))
        if not any(word in command for word in BUILDS):
            continue
        builders += 1
        props = {p["name"]: p["value"] for p in test.get("properties", [])}
        if "vsnet_build_tree" not in props.get("RESOURCE_LOCK", []) and not props.get("RUN_SERIAL"):
            missing.append(test["name"])
    if builders == 0:
        print("ctest_locks: found no test that builds the tree (is the listing empty?)")
        return 1
    for name in missing:
        print(f"ctest_locks: {name} builds or installs the tree without RESOURCE_LOCK vsnet_build_tree")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
