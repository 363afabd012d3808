#!/usr/bin/env python3
"""Meshes the same inputs with the `refinery` CLI and with Triangle 1.6 (its C program built
with -O3 from the PyPI source distribution's triangle.c, and the PyPI package's in-memory
`triangulate` call) in one run, and prints time, peak memory and triangle count side by side
with the ratios. Every mesh refinery writes is checked by the engine (-C), and every mesh of
refinery and of Triangle by ../shared/tools/check_mesh.py: one that fails stops the run.

    python3 bench/compare.py            # all inputs
    python3 bench/compare.py --quick    # skip the largest inputs

refinery and Triangle run in alternated pairs (3 pairs; 31 when every run is under 0.3 s; each
pair in the other order from the last), and the table gives the best of each and the median of
the pairs' ratios; spade's and the `triangulate` call's timings are the best of 3. Times are
wall-clock seconds of a whole process (read the
.poly, mesh, write .node/.ele) for refinery and for Triangle's program; Triangle's
`triangulate` call is timed alone too (in memory, no file output). Peak memory is the process's
maximum resident set size.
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


def run_mesher(who, argv, poly):
    """A mesher run as a whole process, `argv` then `poly`: wall time and peak RSS
    (CLI_RUNNER), the triangle count of its `.1.ele` and the output stem."""
    import json
    p = subprocess.run([sys.executable, "-c", CLI_RUNNER, *argv, poly], capture_output=True,
                       text=True)
    r = json.loads(p.stdout)
    if r["rc"] != 0:
        raise RuntimeError(f"{who} failed on {poly}: {r['stderr']}")
    stem = poly[:-5] + ".1"
    with open(stem + ".ele") as f:
        r["triangles"] = int(f.readline().split()[0])
    r["stem"] = stem
    r["poly"] = poly
    return r


def run_refinery(poly, switches, extra=(), check_flag="C"):
    return run_mesher("refinery", [CLI, switches + check_flag + "Q", *extra], poly)


def run_triangle_process(tri, poly, switches):
    """Triangle as a whole process, like refinery: read the .poly, mesh, write .node/.ele
    (in a directory of its own, so the outputs do not mix). Wall time and peak RSS."""
    import shutil
    d = os.path.join(os.path.dirname(poly), "triangle-out")
    os.makedirs(d, exist_ok=True)
    dst = os.path.join(d, os.path.basename(poly))
    shutil.copy(poly, dst)
    return run_mesher("triangle", [tri, switches + "Q"], dst)


def run_triangle(poly, switches):
    """The PyPI package's triangulate() in memory, or None when the package is not installed
    (the process column above does not need it)."""
    p = subprocess.run([sys.executable, "-c", TRIANGLE_RUNNER, poly, switches.lstrip("-")],
                       capture_output=True, text=True)
    if p.returncode != 0 and "No module named 'triangle'" in p.stderr:
        return None
    if p.returncode != 0:
        raise RuntimeError(f"triangle failed on {poly}: {p.stderr}")
    import json
    return json.loads(p.stdout)


def check(poly, stem, who):
    """Validates a mesh with check_mesh.py; a mesh that fails fails the benchmark."""
    p = subprocess.run([sys.executable, os.path.join(SHARED, "tools", "check_mesh.py"), poly,
                        stem, "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{who}'s mesh of {poly} fails validation: {p.stdout.strip()[-400:]}")
    return "PASS"


def square(path):
    with open(path, "w") as f:
        f.write("4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n")


def polygon_with_holes(path, n=10000, holes=20, seed=7):
    """A random smooth polygon of about n vertices with `holes` polygonal holes inside."""
    import math
    import random
    rnd = random.Random(seed)
    per_hole = 100
    outer = n - holes * per_hole
    # Outer boundary: a radius function with a few random harmonics (star-shaped, smooth).
    harm = [(k, rnd.uniform(0, 0.04), rnd.uniform(0, 2 * math.pi)) for k in range(2, 9)]
    pts, segs, hole_pts = [], [], []
    for i in range(outer):
        t = 2 * math.pi * i / outer
        r = 1.0 + sum(a * math.cos(k * t + ph) for k, a, ph in harm)
        pts.append((r * math.cos(t), r * math.sin(t)))
    segs += [(i, (i + 1) % outer) for i in range(outer)]
    # Holes on a ring of radius 0.55 and in the middle, radius 0.07.
    centres = [(0.55 * math.cos(2 * math.pi * j / (holes - 1)), 0.55 * math.sin(2 * math.pi * j / (holes - 1)))
               for j in range(holes - 1)] + [(0.0, 0.0)]
    for (cx, cy) in centres:
        base = len(pts)
        rr = 0.07 * rnd.uniform(0.7, 1.0)
        for i in range(per_hole):
            t = 2 * math.pi * i / per_hole
            pts.append((cx + rr * math.cos(t), cy + rr * math.sin(t)))
        segs += [(base + i, base + (i + 1) % per_hole) for i in range(per_hole)]
        hole_pts.append((cx, cy))
    with open(path, "w") as f:
        f.write(f"{len(pts)} 2 0 0\n")
        for i, (x, y) in enumerate(pts):
            f.write(f"{i + 1} {x!r} {y!r}\n")
        f.write(f"{len(segs)} 0\n")
        for i, (a, b) in enumerate(segs):
            f.write(f"{i + 1} {a + 1} {b + 1}\n")
        f.write(f"{len(hole_pts)}\n")
        for i, (x, y) in enumerate(hole_pts):
            f.write(f"{i + 1} {x!r} {y!r}\n")


SPADE = os.path.join(ROOT, "target", "release", "spade-refine")


def run_spade(poly, angle, area):
    """spade's CDT + refine, best of REPEAT runs (its own timing), with its peak RSS."""
    import json
    args = [SPADE, poly, str(angle)] + ([area] if area else [])
    best = None
    for _ in range(REPEAT):
        p = subprocess.run([sys.executable, "-c", CLI_RUNNER, *args], capture_output=True,
                           text=True)
        r = json.loads(p.stdout)
        if r["rc"] != 0:
            return None
        q = subprocess.run(args, capture_output=True, text=True)
        out = json.loads(q.stdout)
        out["peak_kb"] = r["peak_kb"]
        out["process_seconds"] = r["seconds"]
        if best is None or out["cdt_seconds"] + out["refine_seconds"] < best["cdt_seconds"] + best["refine_seconds"]:
            best = out
    return best


REPEAT = 3


def paired(run_a, run_b):
    """Alternated runs of `run_a` and `run_b` (REPEAT pairs; 31 when every run takes under
    0.3 s): the fastest of each, and the median of the pairs' ratios a / b. A pair runs under
    the same load, so the median ratio holds still where the machine's speed wanders (the
    best of 15 of each side put the polygon with holes at 0.90 and 1.02 in two runs)."""
    a, b, n = [], [], REPEAT
    while len(a) < n:
        if len(a) % 2 == 0:  # each pair in the other order from the last
            a.append(run_a())
            b.append(run_b())
        else:
            b.append(run_b())
            a.append(run_a())
        if len(a) == REPEAT and max(r["seconds"] for r in a + b) < 0.3:
            n = 31
    ratios = sorted(x["seconds"] / max(y["seconds"], 1e-9) for x, y in zip(a, b))
    return (min(a, key=lambda x: x["seconds"]), min(b, key=lambda x: x["seconds"]),
            ratios[len(ratios) // 2])


def refinery_phases(poly, switches, extra=()):
    """The CLI's own -V timing, best of REPEAT runs: (initial CDT ms, refinement ms)."""
    import re
    best = (float("inf"), float("inf"))
    for _ in range(REPEAT):
        p = subprocess.run([CLI, switches + "V", *extra, poly], capture_output=True, text=True)
        m = re.search(r"initial CDT ([\d.]+) ms, refinement ([\d.]+) ms", p.stdout)
        if m:
            c, r = float(m.group(1)), float(m.group(2))
            if c + r < sum(best):
                best = (c, r)
    return best


def parse_switches(sw):
    import re
    q = re.search(r"q([\d.]+)", sw)
    a = re.search(r"a([\d.e-]+)", sw)
    return (float(q.group(1)) if q else 20.0), (a.group(1) if a else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="skip the 4e6-triangle square")
    ap.add_argument("--no-wasm", action="store_true", help="skip the wasm engine in Chromium")
    args = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "refinery-cli", "-p", "spade-bench"],
                   cwd=ROOT, check=True)
    tmp = tempfile.mkdtemp(prefix="refinery-bench-")
    jobs = []
    sq = os.path.join(tmp, "square.poly")
    square(sq)
    for n, a in [(1e5, "0.0000158"), (1e6, "0.00000158")] + ([] if args.quick else [(4e6, "0.000000395")]):
        jobs.append((f"unit square ~{n:.0e} q30", sq, f"-pq30a{a}", ()))
    holes = os.path.join(tmp, "polygon_holes_10000.poly")
    polygon_with_holes(holes)
    jobs.append(("polygon 1e4 vertices, 20 holes, q25", holes, "-pq25", ()))
    smalls = []
    import json
    with open(os.path.join(SHARED, "cases", "index.json")) as f:
        for c in json.load(f):
            if "small_angle" in c["tags"]:
                smalls.append(c["name"])
    for case in smalls:
        src = os.path.join(SHARED, "cases", case + ".poly")
        dst = os.path.join(tmp, case + ".poly")
        with open(src) as f, open(dst, "w") as g:
            g.write(f.read())
        jobs.append((f"{case} q20.7 --terminator", dst, "-pq20.7", ("--terminator",)))

    # Built from the PyPI sdist's triangle.c with -O3, as bench/mesher.py does.
    from mesher import triangle_binary
    tri = triangle_binary(None)
    print(f"machine: {os.cpu_count()} cores; {time.strftime('%Y-%m-%d')}")
    print("time: whole processes (read .poly, mesh, write .node/.ele) for refinery and for Triangle's")
    print("C program (-O3); 'Tri call' is the PyPI package's triangulate() in memory; spade: its CDT +")
    print("refine (no file output). refinery and Triangle alternated, 3 pairs (31 when under 0.3 s), AB then BA: the best of each,")
    print("ratio = refinery's best / the other's, 'pair med' = the median of the pairs' ratios. spade: best of 3. MB: peak RSS.")
    print("Every mesh of refinery and Triangle is validated by check_mesh.py; a failure stops the run.")
    print(f"{'input':44} {'refinery s':>10} {'Triangle s':>10} {'ratio':>6} {'pair med':>8} {'Tri call s':>10} {'spade s':>8} {'ratio':>6}   "
          f"{'ref MB':>7} {'Tri MB':>7} {'spd MB':>7}   {'refinery':>9} {'Triangle':>9} {'spade':>9}  "
          f"{'us/tri ref':>10} {'us/tri spd':>10}")
    for name, poly, sw, extra in jobs:
        # Timed without -C (the engine's check is an extra pass), alternated; then checked.
        r, t, med = paired(lambda: run_refinery(poly, sw, extra, check_flag=""),
                           lambda: run_triangle_process(tri, poly, sw))
        run_refinery(poly, sw, extra, check_flag="C")
        check(poly, r["stem"], "refinery")
        check(t["poly"], t["stem"], "Triangle")
        calls = [run_triangle(poly, sw) for _ in range(REPEAT)]
        tc_s = min(c["seconds"] for c in calls) if all(calls) else float("nan")
        angle, area = parse_switches(sw)
        sp = run_spade(poly, angle, area) if not extra else None
        cdt_ms, ref_ms = refinery_phases(poly, sw, extra)
        sp_s = (sp["cdt_seconds"] + sp["refine_seconds"]) if sp else float("nan")
        sp_tris = sp["triangles"] if sp else 0
        print(f"{name:44} {r['seconds']:10.3f} {t['seconds']:10.3f} {r['seconds'] / max(t['seconds'], 1e-9):6.2f} {med:8.2f} "
              f"{tc_s:10.3f} {sp_s:8.3f} {r['seconds'] / sp_s if sp else float('nan'):6.2f}   "
              f"{r['peak_kb'] / 1024:7.1f} {t['peak_kb'] / 1024:7.1f} {(sp['peak_kb'] / 1024) if sp else float('nan'):7.1f}   "
              f"{r['triangles']:9d} {t['triangles']:9d} {sp_tris:9d}  "
              f"{1e3 * (cdt_ms + ref_ms) / max(r['triangles'], 1):10.3f} "
              f"{(1e6 * sp_s / max(sp_tris, 1)) if sp else float('nan'):10.3f}")
        sys.stdout.flush()

    # The initial CDT alone: polygons of 1e4 and 1e5 vertices.
    print()
    print("(refinery: its -V phase time of the CDT; Triangle: its whole -p process, best of 3)")
    print(f"{'initial CDT of a smooth polygon':44} {'refinery ms':>11} {'Triangle ms':>11} {'ratio':>6} {'spade ms':>9}")
    for n in [10000, 100000]:
        poly = os.path.join(tmp, f"smooth_{n}.poly")
        subprocess.run([sys.executable, os.path.join(SHARED, "tools", "gen_pslg.py"), "--case",
                        "random_smooth", "--n", str(n), "-o", poly], check=True, capture_output=True)
        cdt_ms, _ = refinery_phases(poly, "-p")
        t = min((run_triangle_process(tri, poly, "-p") for _ in range(REPEAT)),
                key=lambda x: x["seconds"])
        check(t["poly"], t["stem"], "Triangle")
        sp = run_spade(poly, 0.0, None) if n <= 10000 else None  # spade's bulk CDT is slow here
        sp_ms = 1e3 * sp["cdt_seconds"] if sp else float("nan")
        label = f"{n} vertices"
        print(f"{label:44} {cdt_ms:11.1f} {1e3 * t['seconds']:11.1f} {cdt_ms / (1e3 * t['seconds']):6.2f} {sp_ms:9.1f}")

    if args.no_wasm:
        return
    # The wasm engine in headless Chromium against the native engine, same inputs.
    print()
    print(f"{'wasm engine (Chromium) vs native':44} {'native ms':>9} {'wasm cold':>9} {'wasm warm':>9} {'cold/nat':>8} {'warm/nat':>8}")
    subprocess.run(["bash", os.path.join(ROOT, "scripts", "build-web.sh")], cwd=ROOT, check=True,
                   capture_output=True)
    for n, a in [(1e5, "0.0000158"), (1e6, "0.00000158")]:
        # The same algorithm on both sides: Refinery.refine's defaults are plain Ruppert
        # with circles, which the CLI gives with --ruppert.
        cdt_ms, ref_ms = refinery_phases(sq, f"-pq30a{a}", ("--ruppert",))
        native = cdt_ms + ref_ms
        params = json.dumps({"min_angle": 30.0, "max_area": float(a)})
        p = subprocess.run(["node", os.path.join(ROOT, "bench", "wasm.mjs"), params, sq],
                           capture_output=True, text=True, cwd=ROOT)
        runs = [json.loads(l) for l in p.stdout.splitlines() if l.startswith("{")]
        if len(runs) < 2:
            print(f"wasm bench failed: {p.stderr[-400:]}")
            continue
        cold = runs[0]["refine_ms"]
        warm = min(r["refine_ms"] for r in runs[1:])
        assert all(r["check"] == "ok" for r in runs), runs
        label = "unit square ~%.0e q30 (%d tris)" % (n, runs[1]["triangles"])
        print(f"{label:44} "
              f"{native:9.1f} {cold:9.1f} {warm:9.1f} {cold / native:8.2f} {warm / native:8.2f}")


if __name__ == "__main__":
    main()
