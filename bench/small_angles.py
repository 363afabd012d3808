#!/usr/bin/env python3
"""Small input angles at seeds nobody tuned for: 18 fans of 5, 12 and 30 dangling spokes
(gaps 0.3-2 or 5-20 degrees) and 20 three-segment stars with two segments 0.5, 2, 7 or 15
degrees apart, each in a box, at seeds other than bench/mesher.py's. Runs the default
`refinery -pq<angle>`, `refinery -pq<angle> --terminator=ABCDEF` (§6.3's six conditions)
and `triangle -pq<angle>` on each at 20, 25, 30 and 33 degrees, counts the triangles below
the bound with ../shared/tools/check_mesh.py (--json), and prints per angle and variant the
sum, the geometric mean of the size against Triangle and the runs with more triangles below
the bound than Triangle (listed). usage: bench/small_angles.py
"""
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mesher  # noqa: E402

CHECK = mesher.CHECK
R = mesher.refinery_binary()
T = mesher.triangle_binary(None)
W = tempfile.mkdtemp(prefix="refinery-small-angles-")
def fan(k, seed):
    return mesher.fan_pslg(random.Random(seed), k)


def three(phi, seed):
    return mesher.three_pslg(random.Random(seed), phi)


inputs=[]
for k in (5, 12, 30):
    for s in range(6):
        inputs.append((f"fan{k}-{s}", fan(k, 777 + 31 * k + s)))
for phi in (0.5, 2.0, 7.0, 15.0):
    for s in range(5):
        inputs.append((f"three{phi}-{s}", three(phi, 999 + int(10 * phi) + s)))
def run(tool, stem, q, extra):
    """(triangles below the bound by check_mesh.py, triangles) of one run."""
    subprocess.run([tool, f"-pq{q}Q"] + extra + [stem + ".poly"], check=True,
                   capture_output=True)
    js = stem + ".json"
    subprocess.run([sys.executable, CHECK, stem + ".poly", stem + ".1", "--min-angle", str(q),
                    "--json", js, "--quiet"], check=True, capture_output=True)
    with open(js) as f:
        below = json.load(f)["quality"]["n_below_requested"]
    with open(stem + ".1.ele") as f:
        return below, int(f.readline().split()[0])
variants = [("default", R, []), ("A-F", R, ["--terminator=ABCDEF"]), ("triangle", T, [])]
tot = {}
worse = {}
for name, (pts, segs) in inputs:
    for q in (20, 25, 30, 33):
        res = {}
        for vn, tool, extra in variants:
            stem = f"{W}/{name}-{vn}"
            mesher.write_poly(stem + ".poly", pts, segs)
            res[vn] = b, n = run(tool, stem, q, extra)
            t = tot.setdefault((vn, q), [0, 0.0, 0]); t[0] += b; t[1] += math.log(n); t[2] += 1
        for vn in ("default", "A-F"):
            if res[vn][0] > res["triangle"][0]:
                worse.setdefault((vn, q), []).append((name, res[vn][0], res["triangle"][0]))
print(f"# {len(inputs)} inputs; below: triangles below the bound in all (check_mesh.py); "
      "size: geometric mean of triangles / Triangle's; worse: runs with more below than Triangle")
print(f"{'angle':>5}  " + "  ".join(f"{vn:>8} below  size  worse" for vn, _, _ in variants))
for q in (20, 25, 30, 33):
    cells = []
    for vn, _, _ in variants:
        b, logs, c = tot[(vn, q)]
        size = math.exp((logs - tot[("triangle", q)][1]) / c)
        cells.append(f"{b:>14}  {size:.3f}  {len(worse.get((vn, q), [])):>5}")
    print(f"{q:>5}  " + "  ".join(cells))
for (vn, q), runs in sorted(worse.items()):
    print(f"{vn} at {q}: " + ", ".join(f"{n} {a} vs {b}" for n, a, b in runs))
shutil.rmtree(W, ignore_errors=True)
