#!/usr/bin/env python3
"""Meshes the same inputs with the `refinery` CLI and with Triangle (the PyPI package
`triangle`, which bundles Shewchuk's Triangle) in one run, and prints time, peak memory and
triangle count side by side with the ratios. Every mesh refinery writes is checked by the
engine (-C) and by ../shared/tools/check_mesh.py.

    python3 bench/compare.py            # all inputs
    python3 bench/compare.py --quick    # skip the largest inputs

Times are wall-clock seconds of a whole process (read the .poly, mesh, write .node/.ele)
for refinery, and of Triangle's `triangulate` call alone (in-memory, no file output; its
Python process is excluded). Peak memory is the child process's maximum resident set size
(for Triangle: its Python process, minus the same process before the call).
"""
import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
CLI = os.path.join(ROOT, "target", "release", "refinery")

TRIANGLE_RUNNER = r"""
import sys, time, resource, json
import numpy as np
import triangle

def read_poly(path):
    toks = []
    for line in open(path):
        line = line.split('#')[0].split()
        if line:
            toks.append(line)
    it = iter(toks)
    h = next(it); nv = int(h[0]); nm = int(h[3]) if len(h) > 3 else 0
    na = int(h[2]) if len(h) > 2 else 0
    vs = []; base = None
    for _ in range(nv):
        t = next(it)
        if base is None: base = int(t[0])
        vs.append((float(t[1]), float(t[2])))
    h = next(it); ns = int(h[0])
    segs = []
    for _ in range(ns):
        t = next(it); segs.append((int(t[1]) - base, int(t[2]) - base))
    holes = []
    try:
        nh = int(next(it)[0])
        for _ in range(nh):
            t = next(it); holes.append((float(t[1]), float(t[2])))
    except StopIteration:
        pass
    return vs, segs, holes

vs, segs, holes = read_poly(sys.argv[1])
d = {"vertices": np.array(vs, dtype=float)}
if segs: d["segments"] = np.array(segs, dtype=np.int32)
if holes: d["holes"] = np.array(holes, dtype=float)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
out = triangle.triangulate(d, sys.argv[2])
t1 = time.perf_counter()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"seconds": t1 - t0, "triangles": int(len(out["triangles"])),
                  "peak_kb": after, "delta_kb": after - before}))
"""


# A fresh Python parent per run, so that RUSAGE_CHILDREN's peak is this run's alone.
CLI_RUNNER = r"""
import sys, time, resource, subprocess, json
t0 = time.perf_counter()
p = subprocess.run(sys.argv[1:], capture_output=True, text=True)
t1 = time.perf_counter()
print(json.dumps({"rc": p.returncode, "stderr": p.stderr, "seconds": t1 - t0,
                  "peak_kb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}))
"""


def run_refinery(poly, switches, extra=(), check_flag="C"):
    import json
    p = subprocess.run([sys.executable, "-c", CLI_RUNNER, CLI, switches + check_flag + "Q",
                        *extra, poly], capture_output=True, text=True)
    r = json.loads(p.stdout)
    if r["rc"] != 0:
        raise RuntimeError(f"refinery failed on {poly}: {r['stderr']}")
    stem = poly[:-5] + ".1"
    with open(stem + ".ele") as f:
        r["triangles"] = int(f.readline().split()[0])
    r["stem"] = stem
    return r


def run_triangle(poly, switches):
    p = subprocess.run([sys.executable, "-c", TRIANGLE_RUNNER, poly, switches.lstrip("-")],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"triangle failed on {poly}: {p.stderr}")
    import json
    return json.loads(p.stdout)


def check(poly, stem):
    p = subprocess.run([sys.executable, os.path.join(SHARED, "tools", "check_mesh.py"), poly,
                        stem, "--quiet"], capture_output=True, text=True)
    return "PASS" if p.returncode == 0 else "FAIL: " + p.stdout.strip()[-200:]


def square(path):
    with open(path, "w") as f:
        f.write("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="skip the 4e6-triangle square")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "refinery-cli"], cwd=ROOT, check=True)
    tmp = tempfile.mkdtemp(prefix="refinery-bench-")
    jobs = []
    sq = os.path.join(tmp, "square.poly")
    square(sq)
    for n, a in [(1e5, "0.0000158"), (1e6, "0.00000158")] + ([] if args.quick else [(4e6, "0.000000395")]):
        jobs.append((f"unit square ~{n:.0e} q30", sq, f"-pq30a{a}"))
    big = os.path.join(tmp, "smooth_10000.poly")
    subprocess.run([sys.executable, os.path.join(SHARED, "tools", "gen_pslg.py"), "--case",
                    "random_smooth", "--n", "10000", "-o", big], check=True, capture_output=True)
    jobs.append(("random smooth polygon 1e4 vertices q25", big, "-pq25"))
    for case in ["wedge_5", "fan_36", "three_seg_phi5_next175", "long_tiny_tip_90deg_1e-4"]:
        src = os.path.join(SHARED, "cases", case + ".poly")
        dst = os.path.join(tmp, case + ".poly")
        with open(src) as f, open(dst, "w") as g:
            g.write(f.read())
        jobs.append((f"{case} q20.7", dst, "-pq20.7"))

    print(f"{'input':42} {'refinery s':>10} {'Triangle s':>10} {'ratio':>6}   "
          f"{'refinery MB':>11} {'Triangle MB':>11}   {'refinery tris':>13} {'Triangle tris':>13}  check")
    for name, poly, sw in jobs:
        # Timed without -C (the engine's check is an extra O(n log n) pass), then checked.
        r = run_refinery(poly, sw, check_flag="")
        run_refinery(poly, sw, check_flag="C")
        t = run_triangle(poly, sw)
        ok = check(poly, r["stem"])
        print(f"{name:42} {r['seconds']:10.3f} {t['seconds']:10.3f} {r['seconds'] / max(t['seconds'], 1e-9):6.2f}   "
              f"{r['peak_kb'] / 1024:11.1f} {t['delta_kb'] / 1024:11.1f}   {r['triangles']:13d} {t['triangles']:13d}  {ok}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
