#!/usr/bin/env python3
"""Where refinery makes more triangles than Triangle on ../shared/real-inputs (the runs
bench/real.py lists at 1.05x or more): what each mesher leaves there, and how much of the gap
is the input's orientation. For each input and angle it prints, every mesh validated by
check_mesh.py:
  - refinery's default, refinery with --terminator=off (no Terminator, no shells) and
    Triangle 1.6: triangles, triangles below the bound, the smallest angle;
  - both meshers' triangle counts on the input's 8 exact images under the square's symmetries
    (x -> -x, y -> -y, x <-> y: exact in floating point; holes and regions moved with it);
  - and on 8 copies with every coordinate moved by a relative 1e-12 at random (the same 8
    copies for both): a count that moves there hangs on the input's exact ties (cocircular
    vertices, equal edges), not on its orientation.

usage: bench/larger.py [--refinery PATH] [--triangle PATH] [NAME:ANGLE ...]
(default: cgal_butterfly:33 tnet_ne10m_3335_1:33 oscad_ex009_fan_top:33). What it prints is
also appended, dated, to bench/results.md.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from real import ROOT, SHARED, record, run  # noqa: E402

IMAGES = [lambda x, y: (x, y), lambda x, y: (-x, y), lambda x, y: (x, -y), lambda x, y: (-x, -y),
          lambda x, y: (y, x), lambda x, y: (-y, x), lambda x, y: (y, -x), lambda x, y: (-y, -x)]


def image(lines, g):
    """The .poly text `lines` with every vertex, hole and region point moved by `g`."""
    toks = lambda l: l.split("#")[0].split()
    rows = [(i, toks(l)) for i, l in enumerate(lines) if toks(l)]
    out, it = list(lines), iter(rows)

    def move(count):
        for _ in range(count):
            i, t = next(it)
            x, y = g(float(t[1]), float(t[2]))
            out[i] = " ".join([t[0], repr(x), repr(y)] + t[3:])

    i, t = next(it)
    move(int(t[0]))
    i, t = next(it)
    for _ in range(int(t[0])):
        next(it)
    i, t = next(it)
    move(int(t[0]))
    try:
        i, t = next(it)
        move(int(t[0]))
    except StopIteration:
        pass
    return out


def jitter(k):
    """The k-th copy's move: each coordinate times 1 + a uniform relative 1e-12 (seeded)."""
    import random
    rnd = random.Random(k)
    return lambda x, y: (x * (1 + rnd.uniform(-1e-12, 1e-12)), y * (1 + rnd.uniform(-1e-12, 1e-12)))


def counts(tool, poly, angle, work, moves=None):
    lines = open(poly).read().split("\n")
    out = []
    for k, g in enumerate(moves() if moves else IMAGES):
        d = tempfile.mkdtemp(dir=work)
        p = os.path.join(d, os.path.basename(poly))
        open(p, "w").write("\n".join(image(lines, g)))
        r = run(tool, [], p, angle, work)
        out.append(r["triangles"] if r and "triangles" in r else None)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--refinery", default=os.path.join(ROOT, "target", "release", "refinery"))
    ap.add_argument("--triangle", default=None)
    ap.add_argument("runs", nargs="*",
                    default=["cgal_butterfly:33", "tnet_ne10m_3335_1:33", "oscad_ex009_fan_top:33"])
    a = ap.parse_args()
    tri = a.triangle or subprocess.run([os.path.join(SHARED, "tools", "build_triangle.sh"),
                                        os.path.join(ROOT, "target", "triangle-c")],
                                       capture_output=True, text=True, check=True).stdout.strip().splitlines()[-1]
    work = tempfile.mkdtemp()
    out = []
    for spec in a.runs:
        name, angle = spec.rsplit(":", 1)
        angle = float(angle)
        poly = os.path.join(SHARED, "real-inputs", name + ".poly")
        out.append(f"{name} at {angle:g}:")
        for label, tool, args in [("refinery", a.refinery, []),
                                  ("refinery --terminator=off", a.refinery, ["--terminator=off"]),
                                  ("triangle", tri, [])]:
            r = run(tool, args, poly, angle, work)
            if not r or "error" in r:
                out.append(f"  {label:27} {r}")
                continue
            out.append(f"  {label:27} {r['triangles']:7} triangles, {r['below']:4} below the bound, "
                       f"smallest angle {r['min']:.2f}")
        for label, tool in [("refinery", a.refinery), ("triangle", tri)]:
            c = counts(tool, poly, angle, work)
            out.append(f"  {label:9} on the 8 images: {' '.join(str(x) for x in c)}"
                       f"  (min {min(x for x in c if x)}, max {max(x for x in c if x)})")
        for label, tool in [("refinery", a.refinery), ("triangle", tri)]:
            # A fresh generator per tool: both mesh the same 8 copies.
            c = counts(tool, poly, angle, work, lambda: [jitter(k) for k in range(8)])
            out.append(f"  {label:9} on 8 jittered:  {' '.join(str(x) for x in c)}"
                       f"  (min {min(x for x in c if x)}, max {max(x for x in c if x)})")
    shutil.rmtree(work, ignore_errors=True)
    print("\n".join(out))
    record("bench/larger.py", out)


if __name__ == "__main__":
    main()
