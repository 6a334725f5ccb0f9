#!/usr/bin/python3
"""ctest random_whole_arm_scenes: scripts/random_whole_arm writes valid
scenes (vsnet validate), scene i does not depend on --n, and its independent
capsule checker agrees with vsnet check on each scene's start configuration
(a lower bound within 3 mm of vsnet's exact obstacle clearance)."""
import filecmp
import glob
import importlib.machinery
import os
import re
import shutil
import subprocess
import sys

src, build = sys.argv[1], sys.argv[2]
vsnet = os.path.join(build, "vsnet")
script = os.path.join(src, "scripts", "random_whole_arm")
out = os.path.join(build, "test_random_whole_arm")
shutil.rmtree(out, ignore_errors=True)


def gen(n, d):
    subprocess.run(["/usr/bin/python3", script, "--n", str(n), "--seed", "3", "--scenes-only",
                    "--out", d, "--vsnet", vsnet], check=True)
    return sorted(glob.glob(os.path.join(d, "scenes", "*.yaml")))


files = gen(6, os.path.join(out, "a"))
assert len(files) == 6, files
assert {os.path.basename(f).split("_")[0] for f in files} == {"shelf", "box", "cage", "table", "under", "trap"}
subprocess.run([vsnet, "validate"] + files, check=True)
few = gen(2, os.path.join(out, "b"))
for f in few:
    assert filecmp.cmp(f, os.path.join(out, "a", "scenes", os.path.basename(f)), shallow=False), f

rw = importlib.machinery.SourceFileLoader("random_whole_arm", script).load_module()
urdf = rw.Urdf(os.path.join(src, "assets", "robots", "panda.urdf"))
trace = os.path.join(out, "a", "start_q.csv")
for f in files:
    p = subprocess.run([vsnet, "check", f, "--trace", trace], capture_output=True, text=True)
    m = rw.CLEAR_RE.search(p.stdout)
    assert p.returncode == 0 and m, p.stdout + p.stderr
    exact = float(m.group(1))
    ind, link, ob = rw.trace_min_distance(urdf, rw.obstacles_of(f), trace, ground=False)
    print("%s: vsnet check %.4f m (%s / %s), independent %.4f m (%s / %s)"
          % (os.path.basename(f), exact, m.group(2), m.group(3), ind, link, ob))
    if m.group(3) != "ground":      # vsnet's nearest pair is an obstacle: compare
        assert exact - 0.003 <= ind <= exact + 1e-6, (f, exact, ind)
print("ok")
