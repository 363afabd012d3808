#!/usr/bin/env python3
"""The Python wheel refinery_mesh (built by scripts/pack.sh, installed into a temporary
virtualenv) against the triangle package from PyPI (Triangle 1.6) in one Python process: the
unit square at `pq30a<A>` for about 1e4, 1e5 and 1e6 triangles, the same switches for both,
median times of several runs and their ratio (the goal: at most 0.6 of triangle's time at
1e6). Appends its table, dated, to bench/results.md.

usage: bench/packages.py [--wheel dist/pack/refinery_mesh-*.whl] [--no-record]
"""
import glob
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

MEASURE = r"""
import statistics, sys, time
import numpy as np
import refinery_mesh, triangle
sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
      "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}
print("size      switches            refinery_mesh                 triangle                time ratio")
for target, reps in ((1e4, 9), (1e5, 5), (1e6, 3)):
    a = 1.58 / target  # the unit square at q30 makes about 1.58 / a triangles
    opts = "pq30a" + np.format_float_positional(a, precision=4, unique=False, fractional=False, trim="-")
    refinery_mesh.triangulate(sq, opts); triangle.triangulate(sq, opts)  # warm-up
    ours, theirs = [], []
    for _ in range(reps):
        t0 = time.perf_counter(); m = refinery_mesh.triangulate(sq, opts); ours.append(time.perf_counter() - t0)
        t0 = time.perf_counter(); r = triangle.triangulate(sq, opts); theirs.append(time.perf_counter() - t0)
    o, t = statistics.median(ours), statistics.median(theirs)
    print("%-9s %-19s %9d in %8.1f ms      %9d in %8.1f ms      %.2f" % (
        "%.0e" % target, opts, len(m["triangles"]), 1e3 * o, len(r["triangles"]), 1e3 * t, o / t))
    sys.stdout.flush()
"""


def main():
    args = sys.argv[1:]
    wheel = args[args.index("--wheel") + 1] if "--wheel" in args else None
    if wheel is None:
        subprocess.run([os.path.join(ROOT, "scripts", "pack.sh"), "wheel"], check=True)
        wheel = sorted(glob.glob(os.path.join(ROOT, "dist", "pack", "refinery_mesh-*.whl")))[-1]
    with tempfile.TemporaryDirectory() as d:
        venv = os.path.join(d, "venv")
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
        py = os.path.join(venv, "bin", "python")
        subprocess.run([py, "-m", "pip", "install", "--quiet", "--no-index", "--no-deps", wheel], check=True)
        out = subprocess.run([py, "-c", MEASURE], cwd=d, check=True, capture_output=True, text=True).stdout
    print(out, end="")
    if "--no-record" not in args:
        import datetime
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                capture_output=True, text=True).stdout.strip()
        stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ")
        with open(os.path.join(ROOT, "bench", "results.md"), "a") as f:
            f.write("\n## bench/packages.py (the wheel against the triangle package 20250106, Python %s), %s (commit %s)\n\n```\n%s```\n"
                    % (sys.version.split()[0], stamp, commit, out))


if __name__ == "__main__":
    main()
