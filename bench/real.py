#!/usr/bin/env python3
"""Refinery's CLI against Triangle 1.6 on ../shared/real-inputs/ (the .poly files other
projects' users sent in, as they sent them): `-pq<angle>` and nothing else for both, each
mesh validated by check_mesh.py (--min-angle, --json). Prints, per input and angle, both
triangle counts and the triangles below the bound, then the runs where refinery leaves more
triangles below the bound than Triangle and those where it makes 1.05x Triangle's triangles or
more, and the geometric mean of the size ratio.

usage: bench/real.py [--angles 30,33] [--refinery PATH] [--triangle PATH] [--only NAME]
                     [--refinery-args "..."] [--jobs 2]
What it prints after the table is also appended, dated, to bench/results.md (the one file of
measured runs), unless --only is given.
A run longer than 120 s is stopped and counted as not finished (Triangle 1.6 never stops on
some of these).
"""
import argparse
import concurrent.futures as cf
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
CHECK = os.path.join(SHARED, "tools", "check_mesh.py")


def run(tool, args, poly, angle, work):
    name = os.path.basename(poly)
    d = tempfile.mkdtemp(dir=work)
    local = os.path.join(d, name)
    shutil.copy(poly, local)
    stem = local[: -len(".poly")]
    try:
        subprocess.run([tool, "-Q", f"-pq{angle}"] + args + [local], check=True, timeout=120,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None
    except subprocess.CalledProcessError as e:
        return {"error": f"exit {e.returncode}"}
    rep = os.path.join(d, "r.json")
    subprocess.run([sys.executable, CHECK, local, stem + ".1", "--min-angle", str(angle),
                    "--json", rep, "--quiet"], stdout=subprocess.DEVNULL)
    if not os.path.exists(rep):
        return {"error": "check_mesh.py could not read the mesh"}
    r = json.load(open(rep))
    q = r["quality"]
    if not r["pass"]:
        return {"error": "invalid: " + "; ".join(r["failures"])}
    return {"triangles": r["mesh_summary"]["n_triangles"], "below": q["n_below_requested"],
            "min": q["min_angle_deg"]}


def record(script, lines):
    """Appends what `script` printed (`lines`), dated, with the commit, to bench/results.md."""
    import datetime
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip()
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ")
    with open(os.path.join(ROOT, "bench", "results.md"), "a") as f:
        f.write(f"\n## {script} {' '.join(sys.argv[1:])}, {when} (commit {rev}, plus the working tree)\n\n```\n"
                + "\n".join(lines) + "\n```\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--angles", default="30,33")
    ap.add_argument("--refinery", default=os.path.join(ROOT, "target", "release", "refinery"))
    ap.add_argument("--triangle", default=None)
    ap.add_argument("--only", default=None)
    ap.add_argument("--refinery-args", default="")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-record", action="store_true", help="do not append to bench/results.md")
    a = ap.parse_args()
    tri = a.triangle or subprocess.run([os.path.join(SHARED, "tools", "build_triangle.sh"),
                                        os.path.join(ROOT, "target", "triangle-c")],
                                       capture_output=True, text=True, check=True).stdout.strip().splitlines()[-1]
    polys = sorted(glob.glob(os.path.join(SHARED, "real-inputs", "*.poly")))
    if a.only:
        polys = [p for p in polys if a.only in os.path.basename(p)]
    angles = [float(x) for x in a.angles.split(",")]
    work = tempfile.mkdtemp()
    jobs = []
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        for p in polys:
            for q in angles:
                jobs.append((p, q, ex.submit(run, a.refinery, a.refinery_args.split(), p, q, work),
                             ex.submit(run, tri, [], p, q, work)))
        more_bad, larger, ratios = [], [], []
        print(f"{'input':40} {'angle':>5} {'refinery':>9} {'below':>6} {'triangle':>9} {'below':>6} {'ratio':>6}")
        for p, q, fr, ft in jobs:
            r, t = fr.result(), ft.result()
            n = os.path.basename(p)[:-5]
            fmt = lambda x: ("-", "-") if x is None else (("err", "err") if "error" in x else (x["triangles"], x["below"]))
            (rt, rb), (tt, tb) = fmt(r), fmt(t)
            ratio = rt / tt if isinstance(rt, int) and isinstance(tt, int) and tt else None
            print(f"{n:40} {q:5g} {rt!s:>9} {rb!s:>6} {tt!s:>9} {tb!s:>6} {ratio and f'{ratio:.3f}' or '-':>6}")
            if isinstance(rb, int) and isinstance(tb, int) and rb > tb:
                more_bad.append((n, q, rb, tb))
            if ratio:
                ratios.append(ratio)
                if ratio >= 1.05:
                    larger.append((n, q, ratio))
    shutil.rmtree(work, ignore_errors=True)
    out = [f"runs: {len(jobs)}; both finished: {len(ratios)}; geometric mean size ratio "
           f"{math.exp(sum(map(math.log, ratios)) / max(1, len(ratios))):.3f}",
           f"more triangles below the bound than Triangle: {len(more_bad)}"]
    out += [f"  {x[0]} at {x[1]:g}: {x[2]} against {x[3]}" for x in more_bad]
    out.append(f"1.05x Triangle's triangles or more: {len(larger)}")
    out += [f"  {x[0]} at {x[1]:g}: {x[2]:.3f}" for x in larger]
    print("\n" + "\n".join(out))
    if not a.only and not a.no_record:
        record("bench/real.py", out)


if __name__ == "__main__":
    main()
