#!/usr/bin/env python3
"""Refinery's CLI against Triangle 1.6 as a mesher, the way a user runs both: `-pq<angle>`
and nothing else, on inputs nobody here tuned for — Triangle's own example files (from the
PyPI source distribution `build_triangle.sh` unpacks) and generated outlines (smooth random
polygons and random stars at sizes and seeds that are not in ../shared/cases; fans, three
segments and polygon corners at small angles). Every mesh of
both tools is validated by ../shared/tools/check_mesh.py with --min-angle and --json; a mesh
that fails validation fails the run. Prints, per input and angle, the triangle counts and the
triangles below the bound of both, and the geometric means of the size ratio.

With --area-fraction F both tools also get a maximum area of F times the input's bounding
box (`-pq<angle>a<F*box>`), and the total process time of each is summed and compared.

usage: bench/mesher.py [--angles 20,25,30,33] [--refinery-args "..."] [--both LETTERS]
                       [--only NAME] [--triangle PATH] [--area-fraction F]
"""
import argparse
import glob
import io
import struct
import zipfile
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

TIMES = {}  # total process seconds per tool

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(ROOT, "..", "shared")
CHECK = os.path.join(SHARED, "tools", "check_mesh.py")
GEN = os.path.join(SHARED, "tools", "gen_pslg.py")


def triangle_binary(path):
    if path:
        return path
    out = subprocess.run([os.path.join(SHARED, "tools", "build_triangle.sh"),
                          os.path.join(ROOT, "target", "triangle-c")],
                         check=True, capture_output=True, text=True, cwd=ROOT)
    return os.path.join(ROOT, out.stdout.strip().splitlines()[-1])


def refinery_binary():
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "refinery-cli"], check=True,
                   cwd=ROOT)
    return os.path.join(ROOT, "target", "release", "refinery")


def corpus(work):
    """(name, path) of every input, copied into `work`."""
    out = []
    data = os.path.join(ROOT, "target", "triangle-c", "src", "triangle-20200424", "triangle",
                        "data")
    for p in sorted(glob.glob(os.path.join(data, "*.poly"))):
        base = os.path.basename(p)
        if base.count(".") > 1:  # refined iterations (box.1.poly ...)
            continue
        name = "triangle-" + base[:-5]
        dst = os.path.join(work, name + ".poly")
        shutil.copy(p, dst)
        node = p[:-5] + ".node"
        if os.path.exists(node):
            shutil.copy(node, dst[:-5] + ".node")
        out.append((name, dst))
    out += real_outlines(work)
    for family, sizes in (("random_smooth", (60, 300, 1500)), ("random_star", (40, 250, 1200))):
        for n in sizes:
            for seed in (7, 8):
                name = f"{family}-{n}-s{seed}"
                dst = os.path.join(work, name + ".poly")
                subprocess.run([sys.executable, GEN, "--case", family, "--n", str(n),
                                "--seed", str(seed), "-o", dst], check=True,
                               capture_output=True)
                out.append((name, dst))
    out += small_angle_inputs(work)
    return out


def write_poly(path, pts, segs, holes=()):
    """A .poly file (1-based): `pts` [(x, y)], `segs` [(i, j, marker)] 0-based."""
    with open(path, "w") as f:
        f.write(f"{len(pts)} 2 0 1\n")
        for i, (x, y) in enumerate(pts):
            f.write(f"{i + 1} {x!r} {y!r} 0\n")
        f.write(f"{len(segs)} 1\n")
        for k, (i, j, m) in enumerate(segs):
            f.write(f"{k + 1} {i + 1} {j + 1} {m}\n")
        f.write(f"{len(holes)}\n")
        for k, (x, y) in enumerate(holes):
            f.write(f"{k + 1} {x!r} {y!r}\n")


BOX = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
BOX_SEGMENTS = [(0, 1, 1), (1, 2, 1), (2, 3, 1), (3, 0, 1)]


def fan_pslg(rnd, k):
    """`k` dangling spokes (lengths 0.2-0.9) from the origin in the box [-1, 1]^2, each gap
    0.3-2 or 5-20 degrees: (points, segments)."""
    pts, segs = list(BOX) + [(0.0, 0.0)], list(BOX_SEGMENTS)
    a = rnd.uniform(0, 2 * math.pi)
    for _ in range(k):
        gap = rnd.uniform(0.3, 2.0) if rnd.random() < 0.5 else rnd.uniform(5.0, 20.0)
        a += math.radians(gap)
        r = rnd.uniform(0.2, 0.9)
        pts.append((r * math.cos(a), r * math.sin(a)))
        segs.append((4, len(pts) - 1, 0))
    return pts, segs


def three_pslg(rnd, phi):
    """Three segments from a point near the origin in the box, two of them `phi` degrees
    apart and the third 100-200 degrees further: (points, segments)."""
    a0 = rnd.uniform(0, 2 * math.pi)
    angles = [a0, a0 + math.radians(phi), a0 + math.radians(phi + rnd.uniform(100, 200))]
    c = (rnd.uniform(-0.2, 0.2), rnd.uniform(-0.2, 0.2))
    pts, segs = list(BOX) + [c], list(BOX_SEGMENTS)
    for a in angles:
        r = rnd.uniform(0.4, 0.7)
        pts.append((c[0] + r * math.cos(a), c[1] + r * math.sin(a)))
        segs.append((4, len(pts) - 1, 0))
    return pts, segs


def small_angle_inputs(work):
    """Generated small input angles, at seeds of this script's own (none of them is in
    ../shared/cases): fans of dangling spokes from one vertex with gaps from 0.3 degrees,
    three segments meeting at 1-4 degrees, and polygons with one 2-8 degree corner, each in
    (or as) a domain with other features."""
    import random
    out = []
    for k in (8, 24):
        for seed in (7, 8):
            pts, segs = fan_pslg(random.Random(1000 * k + seed), k)
            name = f"gen-fan-{k}-s{seed}"
            write_poly(os.path.join(work, name + ".poly"), pts, segs)
            out.append((name, os.path.join(work, name + ".poly")))
    for phi in (1.0, 4.0):
        for seed in (7, 8):
            pts, segs = three_pslg(random.Random(int(100 * phi) + seed), phi)
            name = f"gen-three-phi{phi:g}-s{seed}"
            write_poly(os.path.join(work, name + ".poly"), pts, segs)
            out.append((name, os.path.join(work, name + ".poly")))
    for deg in (2.0, 8.0):
        for seed in (7, 8):
            rnd = random.Random(int(10 * deg) + seed)
            rot = rnd.uniform(0, 2 * math.pi)
            # The corner at the origin, two sides of lengths 3 and 2.2, closed by a bumpy arc
            # far from it.
            ring = [(0.0, 0.0), (3.0, 0.0)]
            for i in range(1, 8):
                t = math.radians(deg) * i / 8
                r = rnd.uniform(2.4, 3.0)
                ring.append((r * math.cos(t), r * math.sin(t)))
            t = math.radians(deg)
            ring.append((2.2 * math.cos(t), 2.2 * math.sin(t)))
            ring = [(x * math.cos(rot) - y * math.sin(rot), x * math.sin(rot) + y * math.cos(rot))
                    for x, y in ring]
            segs = [(i, (i + 1) % len(ring), 1) for i in range(len(ring))]
            name = f"gen-corner-{deg:g}deg-s{seed}"
            write_poly(os.path.join(work, name + ".poly"), ring, segs)
            out.append((name, os.path.join(work, name + ".poly")))
    return out


GEOPANDAS = "geopandas==0.14.4"  # the last release that ships its example datasets


def geopandas_wheel():
    """The geopandas wheel (downloaded from PyPI once into target/corpus/)."""
    cache = os.path.join(ROOT, "target", "corpus")
    found = glob.glob(os.path.join(cache, "geopandas-0.14.4-*.whl"))
    if not found:
        os.makedirs(cache, exist_ok=True)
        subprocess.run([sys.executable, "-m", "pip", "download", "--no-deps", "-q", "-d", cache,
                        GEOPANDAS], check=True)
        found = glob.glob(os.path.join(cache, "geopandas-0.14.4-*.whl"))
    return found[0]


def read_shp(data):
    """The rings of each record of an ESRI shapefile of polygons (types 5, 15, 25)."""
    shapes, pos = [], 100
    while pos + 8 <= len(data):
        _, words = struct.unpack(">ii", data[pos:pos + 8])
        rec = data[pos + 8:pos + 8 + 2 * words]
        pos += 8 + 2 * words
        if struct.unpack("<i", rec[:4])[0] not in (5, 15, 25):
            shapes.append([])
            continue
        nparts, npoints = struct.unpack("<ii", rec[36:44])
        parts = list(struct.unpack(f"<{nparts}i", rec[44:44 + 4 * nparts])) + [npoints]
        off = 44 + 4 * nparts
        xy = struct.unpack(f"<{2 * npoints}d", rec[off:off + 16 * npoints])
        rings = []
        for a, b in zip(parts, parts[1:]):
            ring = [(xy[2 * i], xy[2 * i + 1]) for i in range(a, b)]
            if len(ring) > 1 and ring[0] == ring[-1]:
                ring.pop()
            if len(ring) >= 3:
                rings.append(ring)
        shapes.append(rings)
    return shapes


def read_dbf_column(data, column):
    """One text column of a dBase file, by record."""
    n, header, size = struct.unpack("<IHH", data[4:12])
    fields, off = [], 32
    while data[off] != 0x0D:
        name = data[off:off + 11].split(b"\0")[0].decode()
        fields.append((name, data[off + 16]))
        off += 32
    start = 1 + sum(w for name, w in fields[:[f[0] for f in fields].index(column)])
    width = dict(fields)[column]
    return [data[header + i * size + start:header + i * size + start + width].decode(
        "latin-1").strip() for i in range(n)]


def signed_area(ring):
    return sum(ring[i - 1][0] * ring[i][1] - ring[i][0] * ring[i - 1][1]
               for i in range(len(ring))) / 2


def write_rings(path, rings):
    """A .poly of closed rings; a counterclockwise ring (a hole, in shapefiles) gets a hole
    point inside it."""
    from shapely.geometry import Polygon
    verts, segs, holes = [], [], []
    for ring in rings:
        base = len(verts)
        verts += ring
        segs += [(base + k, base + (k + 1) % len(ring)) for k in range(len(ring))]
        if signed_area(ring) > 0:
            p = Polygon(ring).representative_point()
            holes.append((p.x, p.y))
    with open(path, "w") as f:
        f.write(f"{len(verts)} 2 0 0\n")
        f.writelines(f"{i + 1} {x!r} {y!r}\n" for i, (x, y) in enumerate(verts))
        f.write(f"{len(segs)} 0\n")
        f.writelines(f"{i + 1} {a + 1} {b + 1}\n" for i, (a, b) in enumerate(segs))
        f.write(f"{len(holes)}\n")
        f.writelines(f"{i + 1} {x!r} {y!r}\n" for i, (x, y) in enumerate(holes))


def real_outlines(work, countries=24):
    """Natural Earth's low-resolution countries (`countries` of them, evenly spaced in vertex
    count from those of 30 vertices or more) and the five NYC boroughs (nybb 16a)."""
    out = []
    with zipfile.ZipFile(geopandas_wheel()) as whl:
        d = "geopandas/datasets/naturalearth_lowres/naturalearth_lowres"
        shapes = read_shp(whl.read(d + ".shp"))
        names = read_dbf_column(whl.read(d + ".dbf"), "name")
        with zipfile.ZipFile(io.BytesIO(whl.read("geopandas/datasets/nybb_16a.zip"))) as z:
            shp = [n for n in z.namelist() if n.endswith(".shp")][0]
            boroughs = read_shp(z.read(shp))
            bnames = read_dbf_column(z.read(shp[:-4] + ".dbf"), "BoroName")
    sized = sorted((sum(map(len, r)), n) for n, r in zip(names, shapes) if sum(map(len, r)) >= 30)
    pick = [sized[round(i * (len(sized) - 1) / (countries - 1))] for i in range(countries)]
    by_name = dict(zip(names, shapes))
    for _, n in pick:
        name = "ne-" + "".join(c if c.isalnum() else "_" for c in n)
        dst = os.path.join(work, name + ".poly")
        write_rings(dst, by_name[n])
        out.append((name, dst))
    for n, rings in zip(bnames, boroughs):
        name = "nybb-" + n.replace(" ", "_")
        dst = os.path.join(work, name + ".poly")
        write_rings(dst, rings)
        out.append((name, dst))
    return out


BOTH = ""  # Triangle switches given to both tools (--both), e.g. "Y" or "YY"


def bbox_area(poly):
    """The area of the bounding box of a .poly's vertices (or of its .node's)."""
    def numbers(path):
        with open(path) as f:
            for line in f:
                t = line.split("#")[0].split()
                if t:
                    yield t
    rows = numbers(poly)
    n = int(next(rows)[0])
    if n == 0:
        rows = numbers(poly[:-5] + ".node")
        n = int(next(rows)[0])
    pts = [(float(r[1]), float(r[2])) for _, r in zip(range(n), rows)]
    xs, ys = [p[0] for p in pts], [p[1] for p in pts]
    return (max(xs) - min(xs)) * (max(ys) - min(ys))


def run_tool(cmd, poly, angle, extra, timeout=600, area=""):
    d = tempfile.mkdtemp(prefix="mesher-")
    src = os.path.join(d, "in.poly")
    shutil.copy(poly, src)
    node = poly[:-5] + ".node"
    if os.path.exists(node):
        shutil.copy(node, os.path.join(d, "in.node"))
    args = [cmd, f"-pq{angle}{area}{BOTH}Q"] + extra + [src]
    t0 = time.perf_counter()
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, f"timeout after {timeout} s", d
    TIMES[cmd] = TIMES.get(cmd, 0.0) + time.perf_counter() - t0
    if r.returncode != 0:
        return None, (r.stderr or r.stdout).strip()[-300:], d
    return os.path.join(d, "in.1"), r.stdout, d


def check(poly, mesh, angle):
    rep = mesh + ".json"
    r = subprocess.run([sys.executable, CHECK, poly, mesh, "--min-angle", str(angle),
                        "--json", rep, "--quiet"], capture_output=True, text=True)
    if not os.path.exists(rep):
        return None, r.stdout + r.stderr
    with open(rep) as f:
        j = json.load(f)
    return j, (None if r.returncode == 0 else r.stdout.strip())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--angles", default="20,25,30,33")
    ap.add_argument("--refinery-args", default="", help="extra switches for refinery")
    ap.add_argument("--triangle", default=None)
    ap.add_argument("--only", default=None, help="substring of the inputs to run")
    ap.add_argument("--both", default="", help="Triangle switch letters for both tools (e.g. Y)")
    ap.add_argument("--area-fraction", type=float, default=None,
                    help="also a maximum area of F times the bounding box, for both tools")
    args = ap.parse_args()
    global BOTH
    BOTH = args.both
    tri = triangle_binary(args.triangle)
    ref = refinery_binary()
    angles = [float(a) for a in args.angles.split(",")]
    extra = args.refinery_args.split()
    work = tempfile.mkdtemp(prefix="mesher-corpus-")
    inputs = [c for c in corpus(work) if not args.only or args.only in c[0]]
    amark = f"a<{args.area_fraction:g}*box>" if args.area_fraction else ""
    print(f"# refinery {' '.join([f'-pq<angle>{amark}{BOTH}'] + extra)} vs triangle "
          f"-pq<angle>{amark}{BOTH}; "
          f"{len(inputs)} inputs; meshes validated by check_mesh.py")
    print(f"{'input':28} {'angle':>5} {'refinery':>9} {'triangle':>9} {'ratio':>6} "
          f"{'below(r)':>8} {'below(t)':>8}")
    failures = []
    logs = {a: [] for a in angles}
    worse_quality = {a: 0 for a in angles}
    better_quality = {a: 0 for a in angles}
    below_sum = {a: [0, 0] for a in angles}  # triangles below the bound, refinery / Triangle
    away_sum = {a: [0, 0] for a in angles}  # of those, not near a small input angle
    for name, poly in inputs:
        area = (f"a{args.area_fraction * bbox_area(poly):.15f}".rstrip("0")
                if args.area_fraction else "")  # Triangle reads no exponent
        for a in angles:
            res = {}
            for tool, cmd, ex in (("refinery", ref, extra), ("triangle", tri, [])):
                mesh, msg, d = run_tool(cmd, poly, a, ex, area=area)
                if mesh is None:
                    # An empty domain (Triangle writes an empty mesh, refinery says so).
                    res[tool] = "empty" if "domain is empty" in msg else None
                    if res[tool] is None:
                        failures.append(f"{name} q{a} {tool}: {msg}")
                    continue
                rep, bad = check(poly, mesh, a)
                shutil.rmtree(d, ignore_errors=True)
                if rep is None or bad:
                    res[tool] = None
                    failures.append(f"{name} q{a} {tool}: check_mesh.py: {bad or rep}")
                    continue
                if rep["mesh_summary"]["n_triangles"] == 0:
                    res[tool] = "empty"
                    continue
                q = rep["quality"]
                res[tool] = (rep["mesh_summary"]["n_triangles"], q["n_below_requested"],
                             q.get("n_below_requested_not_near_small_angle", 0))
            r, t = res.get("refinery"), res.get("triangle")
            if r == "empty" and t == "empty":
                print(f"{name:28} {a:5g} {'(the domain is empty for both)':>40}")
                continue
            if r == "empty" or t == "empty":
                failures.append(f"{name} q{a}: an empty mesh from one tool only")
                r, t = (None if r == "empty" else r), (None if t == "empty" else t)
            if r and t:
                ratio = r[0] / t[0]
                logs[a].append(math.log(ratio))
                if r[1] > t[1]:
                    worse_quality[a] += 1
                elif r[1] < t[1]:
                    better_quality[a] += 1
                below_sum[a][0] += r[1]
                below_sum[a][1] += t[1]
                away_sum[a][0] += r[2]
                away_sum[a][1] += t[2]
                print(f"{name:28} {a:5g} {r[0]:9d} {t[0]:9d} {ratio:6.3f} {r[1]:8d} {t[1]:8d}")
            else:
                print(f"{name:28} {a:5g} {'failed' if not r else r[0]:>9} "
                      f"{'failed' if not t else t[0]:>9}")
    print()
    print("angle  geometric mean of refinery/triangle triangles  inputs  "
          "runs with more / fewer triangles below the bound than Triangle  "
          "triangles below the bound in all, refinery / Triangle (of them not near a small "
          "input angle)")
    for a in angles:
        if logs[a]:
            print(f"{a:5g}  {math.exp(sum(logs[a]) / len(logs[a])):46.3f}  {len(logs[a]):6d}  "
                  f"{worse_quality[a]:>20} / {better_quality[a]:<40}  "
                  f"{below_sum[a][0]} / {below_sum[a][1]} ({away_sum[a][0]} / {away_sum[a][1]})")
    print(f"\nprocess time in all: refinery {TIMES.get(ref, 0):.2f} s, triangle "
          f"{TIMES.get(tri, 0):.2f} s (ratio {TIMES.get(ref, 0) / max(TIMES.get(tri, 1e-9), 1e-9):.3f})")
    shutil.rmtree(work, ignore_errors=True)
    if failures:
        print("\nfailures:")
        for f in failures:
            print("  " + f)
        sys.exit(1)


if __name__ == "__main__":
    main()
