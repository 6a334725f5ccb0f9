#!/usr/bin/python3
"""Our EDT, scipy.ndimage.distance_transform_edt and OctoMap's DynamicEDT3D on
the same 100^3 and 256^3 grids, side by side: times, ratios, and a checksum
(sum of squared voxel distances) showing that the three agree. Ours also with
its narrower kernels (VSNET_EDT_KERNEL=avx2, =scalar: what CPUs without
AVX-512 run).

    scripts/bench_edt.py [--build BUILD_DIR]

Uses Debian's python3 with python3-numpy / python3-scipy; BUILD_DIR (default
build/) must hold bench/bench_edt (built with DynamicEDT3D when installed).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import ndimage


def make_grid(n, rng):
    """40 random boxes of 2-20% of the edge and the floor layer; [z, y, x]."""
    occ = np.zeros((n, n, n), dtype=np.uint8)
    for _ in range(40):
        x, y, z = rng.integers(0, n, 3)
        lx, ly, lz = rng.integers(n // 50 + 1, n // 5 + 2, 3)
        occ[z:z + lz, y:y + ly, x:x + lx] = 1
    occ[0, :, :] = 1
    return occ


def time_scipy(occ, repeats):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        d = ndimage.distance_transform_edt(occ == 0)
        best = min(best, time.perf_counter() - t)
    return best * 1e3, float(np.rint(d * d).sum())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--build", default=os.path.join(os.path.dirname(__file__), "..", "build"))
    args = parser.parse_args()
    bench = os.path.join(args.build, "bench", "bench_edt")
    if not os.path.exists(bench):
        sys.exit(f"error: {bench} not found: build the bench_edt target first")
    rng = np.random.default_rng(2024)
    with tempfile.TemporaryDirectory() as tmp:
        grids = {}
        for n in (100, 256):
            grids[n] = make_grid(n, rng)
            grids[n].tofile(os.path.join(tmp, f"grid_{n}.u8"))  # C order [z][y][x]: x fastest
        env = dict(os.environ, VSNET_EDT_GRID_DIR=tmp)
        env.pop("VSNET_EDT_KERNEL", None)
        out = subprocess.run([bench, "--benchmark_format=json"], env=env, check=True,
                             capture_output=True, text=True).stdout
        rows = [("vsnet", r) for r in json.loads(out)["benchmarks"]]
        # the narrower kernels that CPUs without AVX-512 run, one thread
        for kernel in ("avx2", "scalar"):
            out = subprocess.run([bench, "--benchmark_format=json", "--benchmark_filter=BM_Edt/[0-9]+/1/"],
                                 env=dict(env, VSNET_EDT_KERNEL=kernel), check=True,
                                 capture_output=True, text=True).stdout
            rows += [(f"vsnet {kernel}", r) for r in json.loads(out)["benchmarks"]]
    ours = {}
    for who, r in rows:
        name = r["name"].split("/")
        ms = r["real_time"] if r["time_unit"] == "ms" else r["real_time"] * 1e-6
        if name[0] == "BM_Edt":
            ours[(who, int(name[1]), int(name[2]))] = (ms, r["checksum"])
        elif name[0] == "BM_DynamicEdt3d":
            ours[("DynamicEDT3D", int(name[1]), 1)] = (ms, r["checksum"])
    print(f"{'grid':>6} {'implementation':<22} {'ms':>9} {'vs scipy':>9} {'vs DynEDT3D':>11}  checksum")
    for n in (100, 256):
        scipy_ms, scipy_sum = time_scipy(grids[n], 3 if n == 100 else 1)
        dyn = ours.get(("DynamicEDT3D", n, 1))
        table = [("scipy", 1, scipy_ms, scipy_sum)]
        if dyn:
            table.append(("DynamicEDT3D", 1, dyn[0], dyn[1]))
        for who, threads in (("vsnet", 1), ("vsnet", 2), ("vsnet avx2", 1), ("vsnet scalar", 1)):
            if (who, n, threads) in ours:
                ms, s = ours[(who, n, threads)]
                table.append((f"{who} ({threads} thread{'s' if threads > 1 else ''})", threads, ms, s))
        for name, _, ms, s in table:
            ratio_dyn = f"{dyn[0] / ms:10.1f}x" if dyn else "        -"
            agree = "ok" if s == scipy_sum else f"DIFFERS ({s:.0f} vs {scipy_sum:.0f})"
            print(f"{n:>4}^3 {name:<22} {ms:9.2f} {scipy_ms / ms:8.1f}x {ratio_dyn}  {agree}")
    print(f"(machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}; times are the best of the runs)")


if __name__ == "__main__":
    main()
