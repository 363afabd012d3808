"""The Python wheel as installed (a fresh virtualenv, `pip install dist/pack/refinery_mesh-*.whl`),
against the `triangle` package from PyPI in the same process: the same keys, dtypes and shapes
on every case of ../shared/cases/ and Triangle's own example files (the triangle package's data)
for the switches p, pq, pq30a, pqD, pqY, r, pqo2, pqe, pqn, pqv, pqA; every mesh valid by
check_mesh.py; the markers on the boundary equal; at most 1.05x Triangle's triangles (on the
input, or on one of its exact mirror images where Triangle's count depends on the orientation:
see SYMMETRIES). Then the
CLI's default mesh vertex for vertex, threads, errors that name their culprit, 1e6 triangles.

Triangle runs in a child process (it exits its host on some inputs and never stops on others):
each input's runs in one child with a time limit.
"""
import concurrent.futures as cf
import json
import os
import pickle
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import pytest

import refinery_mesh

ROOT = os.environ["REFINERY_ROOT"]
SHARED = os.path.join(ROOT, "..", "shared")
CHECK = os.path.join(SHARED, "tools", "check_mesh.py")
CLI = os.environ.get("REFINERY_CLI", os.path.join(ROOT, "target", "debug", "refinery"))


def test_installed_not_the_source_tree():
    assert "site-packages" in refinery_mesh.__file__, refinery_mesh.__file__
    assert not refinery_mesh.__file__.startswith(ROOT)


# ----- the inputs -----

def _inputs():
    import triangle
    out = []
    cases = os.path.join(SHARED, "cases")
    for f in sorted(os.listdir(cases)):
        if f.endswith(".poly"):
            out.append(("cases/" + f[:-5], cases, f[:-5]))
    data = os.path.join(os.path.dirname(triangle.__file__), "data")
    names = sorted({f.split(".")[0] for f in os.listdir(data)
                    if f.endswith(".poly") or f.endswith(".node")})
    for n in names:
        if os.path.exists(os.path.join(data, n + ".poly")) or os.path.exists(os.path.join(data, n + ".node")):
            out.append(("triangle/" + n, data, n))
    return out


INPUTS = _inputs()


def load(directory, name):
    import triangle
    d = triangle.load(directory, name)
    keep = {k: np.asarray(v) for k, v in d.items()
            if k in ("vertices", "segments", "holes", "regions", "vertex_markers", "segment_markers")}
    return keep


def area_of(tri):
    v = tri["vertices"]
    span = v.max(0) - v.min(0)
    return float(span[0] * span[1]) or 1.0


def switch_sets(tri):
    """The switches of the issue, with a0.005 of the bounding box's area for `a` (written
    without an exponent: Triangle would read the `e` of 1e-20 as its switch -e)."""
    a = np.format_float_positional(area_of(tri) / 200, precision=6, unique=False,
                                   fractional=False, trim="-")
    return ["p", "pq", "pq30a" + a, "pqD", "pqY", "pqo2", "pqe", "pqn", "pqv", "pqA"]


TRIANGLE_CHILD = r"""
import pickle, sys, numpy as np, triangle
jobs = pickle.load(sys.stdin.buffer)
out = {}
for key, tri, opts in jobs:
    try:
        out[key] = triangle.triangulate(tri, opts)
    except Exception as e:
        out[key] = str(e)
    sys.stdout.flush()
pickle.dump(out, sys.stdout.buffer)
"""


def run_triangle(jobs, timeout=60):
    """triangle.triangulate on each (key, tri, opts) in a child process: {key: result}, or
    None where the child died or did not finish."""
    try:
        p = subprocess.run([sys.executable, "-c", TRIANGLE_CHILD], input=pickle.dumps(jobs),
                           capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if p.returncode != 0 or not p.stdout:
        return None
    return pickle.loads(p.stdout)


def write_mesh(d, stem, tri, mesh):
    """The input as a .poly and the mesh as .node/.ele (numbered from 0), for check_mesh.py."""
    v = tri["vertices"]
    seg = tri.get("segments", np.zeros((0, 2), int))
    if len(seg) == 0:
        # Points alone: the domain is their convex hull, its edges the segments the checker
        # wants on the boundary (computed here by shapely).
        import shapely
        ring = list(shapely.MultiPoint([tuple(p) for p in v]).convex_hull.exterior.coords)[:-1]
        where = {tuple(map(float, p)): i for i, p in enumerate(v)}
        ids = [where[tuple(map(float, p))] for p in ring]
        seg = np.array([[ids[i], ids[(i + 1) % len(ids)]] for i in range(len(ids))])
    holes = tri.get("holes", np.zeros((0, 2)))
    with open(os.path.join(d, stem + ".poly"), "w") as f:
        f.write("%d 2 0 0\n" % len(v))
        for i, (x, y) in enumerate(v):
            f.write("%d %r %r\n" % (i, float(x), float(y)))
        f.write("%d 0\n" % len(seg))
        for i, (a, b) in enumerate(seg):
            f.write("%d %d %d\n" % (i, a, b))
        f.write("%d\n" % len(holes))
        for i, (x, y) in enumerate(holes):
            f.write("%d %r %r\n" % (i, float(x), float(y)))
    mv, mt = mesh["vertices"], mesh["triangles"]
    with open(os.path.join(d, stem + ".1.node"), "w") as f:
        f.write("%d 2 0 0\n" % len(mv))
        for i, (x, y) in enumerate(mv):
            f.write("%d %r %r\n" % (i, float(x), float(y)))
    with open(os.path.join(d, stem + ".1.ele"), "w") as f:
        f.write("%d %d 0\n" % (len(mt), mt.shape[1]))
        for i, t in enumerate(mt):
            f.write("%d %s\n" % (i, " ".join(str(int(x)) for x in t)))


def _checker():
    import importlib.util
    spec = importlib.util.spec_from_file_location("check_mesh", CHECK)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


CHECKER = _checker()


def check_mesh(d, stem, angle, convex_hull):
    """check_mesh.py's report (its `check`, in this process)."""
    base = os.path.join(d, stem)
    try:
        return CHECKER.check(base + ".poly", base + ".1.node", base + ".1.ele",
                             min_angle=angle or None, convex_hull=convex_hull)
    except Exception as e:  # its own input errors
        return {"pass": False, "error": "%s: %s" % (type(e).__name__, e)}


def boundary_markers(tri, mesh):
    """For each input segment, the set of markers of the output subsegments on it."""
    if "segments" not in mesh or "segments" not in tri or len(tri["segments"]) == 0:
        return {}
    v, s = tri["vertices"].astype(float), tri["segments"]
    a, b = v[s[:, 0]], v[s[:, 1]]
    mv, ms = mesh["vertices"], mesh["segments"]
    mid = 0.5 * (mv[ms[:, 0]] + mv[ms[:, 1]])
    diag = float(np.hypot(*(v.max(0) - v.min(0))))
    out = {}
    d = b - a
    L2 = (d ** 2).sum(1)
    for k, m in enumerate(mid):
        w = m - a
        t = np.clip((w * d).sum(1) / np.where(L2 > 0, L2, 1), 0, 1)
        dist = np.hypot(*(a + t[:, None] * d - m).T)
        i = int(np.argmin(dist))
        if dist[i] <= 1e-9 * diag:
            out.setdefault(i, set()).add(int(mesh["segment_markers"][k, 0]))
    return out


# Triangle's triangle count depends on the orientation of its input, refinery's (nearly) not:
# on long_tiny_tip_90deg_1e-3 with pq, Triangle makes 82 triangles, and 96 on the same input
# mirrored in x (x -> -x, exact in floating point); refinery makes 96 on both. Triangle's queue
# serves equal-length triangles in the order of its data structure, which follows the
# coordinates. So where refinery makes more than 1.05x Triangle's triangles on the input as
# given, Triangle also meshes the input's 7 other exact images under the symmetries of the
# square (mirrors, quarter turns; holes and region points moved with it), in the same run, and
# refinery passes if it is within 1.05x of Triangle's count on one of them: within 1.05x of
# what Triangle makes of that geometry. Each such run is printed.
SYMMETRIES = [lambda x, y: (-x, y), lambda x, y: (x, -y), lambda x, y: (-x, -y),
              lambda x, y: (y, x), lambda x, y: (-y, x), lambda x, y: (y, -x),
              lambda x, y: (-y, -x)]


def mirrored(tri, g):
    """The input under the symmetry g (x, y -> g(x, y)): the same geometry, exactly."""
    t = dict(tri)
    for k in ("vertices", "holes", "regions"):
        if k in t and len(t[k]):
            a = np.array(t[k], dtype=float)
            x, y = g(a[:, 0].copy(), a[:, 1].copy())
            a[:, 0], a[:, 1] = x, y
            t[k] = a
    (ux, uy), (vx, vy) = g(1.0, 0.0), g(0.0, 1.0)
    if "triangles" in t and ux * vy - uy * vx < 0:
        # A mirror turns a prior mesh's triangles clockwise: list their corners the other way.
        t["triangles"] = np.asarray(t["triangles"])[:, ::-1].copy()
    return t


def size_check(failures, notes, name, opts, tri, ours, theirs):
    """At most 1.05x Triangle's triangles on the input, or on one of its exact images."""
    if ours <= 1.05 * theirs:
        return
    jobs = [(k, mirrored(tri, g), opts) for k, g in enumerate(SYMMETRIES)]
    res = run_triangle(jobs) or {}
    counts = [len(r["triangles"]) for r in res.values() if isinstance(r, dict) and "triangles" in r]
    line = "%s %s: %d triangles, %.3fx triangle's %d on the input; triangle on its images: %s" % (
        name, opts, ours, ours / theirs, theirs, sorted(counts))
    if counts and ours <= 1.05 * max(counts):
        notes.append(line)
    else:
        failures.append(line)


def _parity_case(case):
    name, directory, stem = case
    tri = load(directory, stem)
    sets = switch_sets(tri)
    jobs = [(o, tri, o) for o in sets]
    # r: both refine Triangle's own 'p' triangulation (vertices, triangles, segments).
    theirs = run_triangle(jobs)
    failures, notes = [], []
    with tempfile.TemporaryDirectory() as d:
        for k, opts in enumerate(sets):
            ref = None if theirs is None else theirs.get(opts)
            if isinstance(ref, str):
                notes.append("%s %s: triangle raised %s" % (name, opts, ref))
                ref = None
            try:
                ours = refinery_mesh.triangulate(tri, opts)
            except ValueError as e:
                # An input whose segments enclose nothing: refinery says so, where Triangle
                # returns no triangles.
                if ref is not None and len(ref.get("triangles", ())) == 0 and "domain is empty" in str(e):
                    notes.append("%s %s: %s (triangle: no triangles)" % (name, opts, e))
                else:
                    failures.append("%s %s: %s" % (name, opts, e))
                continue
            if ref is not None and "triangles" not in ref:
                # Points alone with p, or segments that enclose nothing: Triangle eats every
                # triangle and returns none; refinery meshes the points' convex hull (the
                # CLI's rule for points) or says the domain is empty.
                notes.append("%s %s: triangle made no mesh; refinery %d triangles" % (
                    name, opts, len(ours["triangles"])))
                ref = None
            if ref is not None:
                if set(ours) != set(ref):
                    failures.append("%s %s: keys %s vs triangle's %s" % (name, opts, sorted(ours), sorted(ref)))
                for key in set(ours) & set(ref):
                    o, r = ours[key], ref[key]
                    if o.dtype != r.dtype or o.ndim != r.ndim or o.shape[1:] != r.shape[1:]:
                        failures.append("%s %s: %s is %s%s, triangle's %s%s" % (
                            name, opts, key, o.dtype, o.shape, r.dtype, r.shape))
                n_in = len(tri["vertices"])
                # Every input vertex at its own index, as given (duplicates too).
                if not np.array_equal(ours["vertices"][:n_in], tri["vertices"].astype(float)):
                    failures.append("%s %s: the input vertices are not the first, in order" % (name, opts))
                if not np.array_equal(ours["vertex_markers"][:n_in], ref["vertex_markers"][:n_in]):
                    failures.append("%s %s: the input vertices' markers differ" % (name, opts))
                if boundary_markers(tri, ours) != boundary_markers(tri, ref):
                    failures.append("%s %s: markers on the boundary differ" % (name, opts))
                nt, rt = len(ours["triangles"]), len(ref["triangles"])
                size_check(failures, notes, name, opts, tri, nt, rt)
            angle = 30 if "q30" in opts else (20 if "q" in opts else 0)
            stemk = "m%d" % k
            write_mesh(d, stemk, tri, ours)
            rep = check_mesh(d, stemk, angle, convex_hull=False)
            if not rep.get("pass"):
                failures.append("%s %s: check_mesh.py: %s" % (name, opts, rep.get("failures") or rep.get("error")))
        # r: refine Triangle's 'p' mesh with both (the same prior mesh).
        if theirs is not None and isinstance(theirs.get("p"), dict) and len(theirs["p"].get("triangles", ())):
            prior = dict(tri)
            prior["vertices"] = theirs["p"]["vertices"]
            prior["triangles"] = theirs["p"]["triangles"]
            prior["vertex_markers"] = theirs["p"]["vertex_markers"]
            if "segments" in theirs["p"]:
                prior["segments"] = theirs["p"]["segments"]
                prior["segment_markers"] = theirs["p"]["segment_markers"]
            prior.pop("holes", None)
            prior.pop("regions", None)
            for opts in ("rpq25", "rq25"):
                ref = run_triangle([("r", prior, opts)])
                ours = refinery_mesh.triangulate(prior, opts)
                if ref and isinstance(ref.get("r"), dict) and "triangles" in ref["r"]:
                    r = ref["r"]
                    if set(ours) != set(r):
                        failures.append("%s %s: keys %s vs %s" % (name, opts, sorted(ours), sorted(r)))
                    for key in set(ours) & set(r):
                        if ours[key].dtype != r[key].dtype or ours[key].shape[1:] != r[key].shape[1:]:
                            failures.append("%s %s: %s is %s%s, triangle's %s%s" % (
                                name, opts, key, ours[key].dtype, ours[key].shape, r[key].dtype, r[key].shape))
                    if opts == "rpq25":
                        size_check(failures, notes, name, opts, prior, len(ours["triangles"]), len(r["triangles"]))
                # The refined mesh is valid over the prior mesh's domain (its PSLG: the
                # input's segments; the convex hull where it has none).
                stemr = "r" + opts
                write_mesh(d, stemr, tri, ours)
                rep = check_mesh(d, stemr, 25, convex_hull=False)
                if "p" in opts and not rep.get("pass"):
                    failures.append("%s %s: check_mesh.py: %s" % (name, opts, rep.get("failures") or rep.get("error")))
    return failures, notes, theirs is None


def test_parity_with_the_triangle_package_on_every_case_and_example():
    failures, notes, unfinished = [], [], []
    with cf.ThreadPoolExecutor(2) as ex:
        for case, (f, n, dnf) in zip(INPUTS, ex.map(_parity_case, INPUTS)):
            failures += f
            notes += n
            if dnf:
                unfinished.append(case[0])
    print("\n".join(notes))
    print("Triangle did not finish (or exited) on:", unfinished)
    assert len(INPUTS) >= 60, len(INPUTS)
    assert len(unfinished) <= 6, unfinished
    assert not failures, "\n".join(failures[:60]) + "\n(%d in all)" % len(failures)


def test_regions_with_A_give_each_triangle_its_region_attribute():
    # A square split by a segment; a region point on each side.
    tri = {"vertices": np.array([[0, 0], [2, 0], [2, 1], [0, 1], [1, 0], [1, 1]], float),
           "segments": np.array([[0, 4], [4, 1], [1, 2], [2, 5], [5, 3], [3, 0], [4, 5]]),
           "regions": np.array([[0.5, 0.5, 7, 0], [1.5, 0.5, 9, 0]], float)}
    m = refinery_mesh.triangulate(tri, "pq30a0.01A")
    c = m["vertices"][m["triangles"]].mean(1)
    want = np.where(c[:, 0] < 1, 7.0, 9.0)
    assert m["triangle_attributes"].shape == (len(m["triangles"]), 1)
    assert np.array_equal(m["triangle_attributes"][:, 0], want)
    # Without A, no attributes (as Triangle).
    assert "triangle_attributes" not in refinery_mesh.triangulate(tri, "pq30a0.01")


# ----- the CLI's default mesh -----

REAL = ["cdt_capital_A", "tnet_superior", "geo_nl_zones", "oscad_ex009_plate"]


def read_poly(path):
    """A .poly with its vertices (no .node), by the format's rules: comments, attributes,
    markers, holes, regions."""
    rows = []
    for line in open(path):
        line = line.split("#", 1)[0].split()
        if line:
            rows.append(line)
    n, dim, natt, nmark = map(int, rows[0][:4])
    v = np.array([[float(r[1]), float(r[2])] for r in rows[1:1 + n]])
    base = int(rows[1][0])
    k = 1 + n
    ns, smark = int(rows[k][0]), int(rows[k][1]) if len(rows[k]) > 1 else 0
    seg = np.array([[int(r[1]) - base, int(r[2]) - base] for r in rows[k + 1:k + 1 + ns]]).reshape(-1, 2)
    k += 1 + ns
    nh = int(rows[k][0])
    holes = np.array([[float(r[1]), float(r[2])] for r in rows[k + 1:k + 1 + nh]]).reshape(-1, 2)
    tri = {"vertices": v, "segments": seg}
    if nh:
        tri["holes"] = holes
    k += 1 + nh
    if k < len(rows):
        nr = int(rows[k][0])
        if nr:
            tri["regions"] = np.array([[float(x) for x in r[1:5]] for r in rows[k + 1:k + 1 + nr]])
    return tri


def read_node(path):
    rows = [l.split("#", 1)[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    n = int(rows[0][0])
    return np.array([[float(r[1]), float(r[2])] for r in rows[1:1 + n]])


def read_ele(path):
    rows = [l.split("#", 1)[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    n = int(rows[0][0])
    return np.array([[int(x) for x in r[1:4]] for r in rows[1:1 + n]])


@pytest.mark.parametrize("name", REAL)
def test_given_only_an_angle_the_cli_default_mesh_vertex_for_vertex(name, tmp_path):
    src = os.path.join(SHARED, "real-inputs", name + ".poly")
    local = tmp_path / (name + ".poly")
    local.write_bytes(open(src, "rb").read())
    subprocess.run([CLI, "-Q", "-pq30", str(local)], check=True)
    v = read_node(str(tmp_path / (name + ".1.node")))
    base = int(open(str(tmp_path / (name + ".1.node"))).read().split("\n")[1].split()[0])
    t = read_ele(str(tmp_path / (name + ".1.ele"))) - base
    m = refinery_mesh.triangulate(read_poly(src), "pq30")
    assert m["vertices"].shape == v.shape
    assert np.array_equal(m["vertices"], v), "vertices differ"
    assert np.array_equal(m["triangles"], t), "triangles differ"


# ----- threads, errors, size -----

def test_threads_mesh_at_once_and_alike():
    sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
          "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}
    one = refinery_mesh.triangulate(sq, "pq30a0.00002")
    # While one call meshes (the GIL released), a Python thread keeps counting.
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0)

    th = threading.Thread(target=count)
    th.start()
    before = ticks[0]
    with cf.ThreadPoolExecutor(4) as ex:
        outs = list(ex.map(lambda _: refinery_mesh.triangulate(sq, "pq30a0.00002"), range(4)))
    during = ticks[0] - before
    stop.set()
    th.join()
    for o in outs:
        assert np.array_equal(o["vertices"], one["vertices"])
        assert np.array_equal(o["triangles"], one["triangles"])
    assert during > 100, "the counting thread ran %d times while 4 meshes were made" % during


def test_errors_name_their_culprit_and_never_exit():
    tri = {"vertices": [[0, 0], [1, 0], [0, 1]], "segments": [[0, 1], [1, 7]]}
    with pytest.raises(ValueError, match=r"segment 1 refers to vertex 7"):
        refinery_mesh.triangulate(tri, "p")
    with pytest.raises(ValueError, match=r"-F is not implemented"):
        refinery_mesh.triangulate({"vertices": [[0, 0], [1, 0], [0, 1]]}, "pF")
    with pytest.raises(ValueError, match=r"unknown switch -k"):
        refinery_mesh.triangulate({"vertices": [[0, 0], [1, 0], [0, 1]]}, "pk")
    with pytest.raises(ValueError, match=r"non-finite"):
        refinery_mesh.triangulate({"vertices": [[0, 0], [1, float("nan")], [0, 1]]}, "")
    with pytest.raises(ValueError, match=r"'vertex'"):
        refinery_mesh.triangulate({"vertex": [[0, 0]]}, "")
    with pytest.raises(ValueError, match=r"segments\[0\] refers to vertex -1"):
        refinery_mesh.triangulate({"vertices": [[0, 0], [1, 0], [0, 1]], "segments": [[-1, 0]]}, "p")
    with pytest.raises(ValueError, match=r"vertices: expected an array of shape \(n, 2\)"):
        refinery_mesh.triangulate({"vertices": [[0, 0, 0]]}, "")
    with pytest.raises(ValueError, match=r"vertex_attributes\[1\] is not finite"):
        refinery_mesh.triangulate({"vertices": [[0, 0], [1, 0], [0, 1]],
                                   "vertex_attributes": [[1.0], [float("nan")], [2.0]]}, "")
    # Still alive, and meshing.
    assert len(refinery_mesh.triangulate({"vertices": [[0, 0], [1, 0], [0, 1]]}, "")["triangles"]) == 1


def test_duplicate_vertices_keep_their_indices_as_in_triangle():
    # Vertex 4 repeats vertex 0; vertex 5 (marker 7) must stay vertex 5.
    tri = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0], [0.5, 0.5]], float),
           "vertex_markers": np.array([0, 0, 0, 0, 0, 7])}
    m = refinery_mesh.triangulate(tri, "")
    assert np.array_equal(m["vertices"][:6], tri["vertices"])
    assert m["vertex_markers"][5, 0] == 7
    assert 4 not in set(m["triangles"].ravel().tolist()), "the duplicate is used by no triangle"
    assert len(m["triangles"]) == 4


def test_an_unmeetable_bound_warns():
    sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
          "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}
    with pytest.warns(RuntimeWarning, match="Steiner-vertex budget"):
        refinery_mesh.triangulate(sq, "pq50S2000")
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        refinery_mesh.triangulate(sq, "pq30a0.01")


def _edges_against(m, size):
    """Each edge's length over the field at its midpoint: (worst, mean)."""
    t, p = m["triangles"], m["vertices"]
    e = np.unique(np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1), axis=0)
    a, b = p[e[:, 0]], p[e[:, 1]]
    mid = (a + b) / 2
    r = np.hypot(*(a - b).T) / np.array([size(x, y) for x, y in mid])
    return r.max(), r.mean()


def test_a_size_field_as_an_expression_or_a_callable_bounds_every_edge():
    # Triangle's -u needs a recompiled Triangle and the triangle package has none: the oracle
    # is the field itself, evaluated here at every edge's midpoint.
    sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
          "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}
    import math
    field = lambda x, y: 0.01 + 0.08 * math.hypot(x - 1, y)  # noqa: E731
    calls = [0]

    def counted(x, y):
        calls[0] += 1
        return field(x, y)

    by_expr = refinery_mesh.triangulate(sq, "pq25", size="0.01 + 0.08*hypot(x - 1, y)")
    by_call = refinery_mesh.triangulate(sq, "pq25", size=counted)
    assert calls[0] > 0
    for m in (by_expr, by_call):
        worst, mean = _edges_against(m, field)
        assert worst <= 1 + 1e-9, "an edge exceeds the field: %g" % worst
        assert mean >= 0.5, "on average more than 2x finer than the field: %g" % mean
        c = m["vertices"][m["triangles"]].mean(axis=1)
        near = lambda x, y: int((np.hypot(c[:, 0] - x, c[:, 1] - y) < 0.2).sum())  # noqa: E731
        assert near(0.9, 0.1) > 4 * near(0.1, 0.9), (near(0.9, 0.1), near(0.1, 0.9))
    plain = refinery_mesh.triangulate(sq, "pq25")
    assert len(by_call["triangles"]) > 20 * len(plain["triangles"])
    # The floor: a field asking for nothing is followed down to it, and no further.
    _, s, _ = refinery_mesh.summary(sq, "pq25", size=lambda x, y: 0.0, size_floor=0.05)
    assert s["size_floor"] == 0.05
    m = refinery_mesh.triangulate(sq, "pq25", size=lambda x, y: 0.0, size_floor=0.05)
    worst, _ = _edges_against(m, lambda x, y: 0.05)
    assert worst <= 1 + 1e-9 and len(m["triangles"]) < 4 * 1.0 / (0.05 ** 2 * 3 ** 0.5 / 4)


def test_a_size_field_that_fails_is_an_error_naming_the_point():
    sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
          "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}

    def boom(x, y):
        raise KeyError("no data here")

    with pytest.raises(ValueError, match=r"size\([-0-9.e]+, [-0-9.e]+\) raised: .*no data here") as e:
        refinery_mesh.triangulate(sq, "pq25", size=boom)
    assert isinstance(e.value.__cause__, KeyError)
    with pytest.raises(ValueError, match=r"returned 'small', not a number"):
        refinery_mesh.triangulate(sq, "pq25", size=lambda x, y: "small")
    with pytest.raises(ValueError, match=r"size: .*'\)' expected"):
        refinery_mesh.triangulate(sq, "pq25", size="0.1 + hypot(x")
    with pytest.raises(ValueError, match=r"unknown name 'eval'"):
        refinery_mesh.triangulate(sq, "pq25", size="eval(x)")
    with pytest.raises(TypeError, match=r"size: an expression .* not int"):
        refinery_mesh.triangulate(sq, "pq25", size=3)
    with pytest.raises(ValueError, match=r"size_floor=-1"):
        refinery_mesh.triangulate(sq, "pq25", size="0.1", size_floor=-1)
    # Still alive, and meshing.
    assert len(refinery_mesh.triangulate(sq, "pq25")["triangles"]) > 0


def test_holes_auto_finds_the_holes_the_hole_points_make():
    # A square with a square hole and, inside the hole, an island: nesting makes the ring
    # between hole and island a hole and the island domain again.
    sq = lambda c, r: [[c - r, c - r], [c + r, c - r], [c + r, c + r], [c - r, c + r]]  # noqa: E731
    v = np.array(sq(0.5, 0.5) + sq(0.5, 0.25) + sq(0.5, 0.1), float)
    s = np.array([[k + i, k + (i + 1) % 4] for k in (0, 4, 8) for i in range(4)])
    given = refinery_mesh.triangulate({"vertices": v, "segments": s, "holes": [[0.5, 0.7]]}, "pq30a0.002")
    auto = refinery_mesh.triangulate({"vertices": v, "segments": s}, "pq30a0.002", holes="auto")
    plain = refinery_mesh.triangulate({"vertices": v, "segments": s}, "pq30a0.002")
    def area_and_ring(m):
        p, t = m["vertices"], m["triangles"]
        a, b, c = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
        area = 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
        g = (a + b + c) / 3
        d = np.max(np.abs(g - 0.5), axis=1)  # the square "radius" of each centroid
        return area.sum(), int(((d > 0.1) & (d < 0.25)).sum()), int((d < 0.1).sum())
    total, ring, island = area_and_ring(auto)
    assert abs(total - (1 - 0.25 + 0.04)) < 1e-12, total
    assert ring == 0 and island > 0, (ring, island)
    assert area_and_ring(given) == area_and_ring(auto)
    assert abs(area_and_ring(plain)[0] - 1) < 1e-12, "without it, no hole"
    with pytest.raises(ValueError, match=r"holes='nesting': 'auto'"):
        refinery_mesh.triangulate({"vertices": v, "segments": s}, "p", holes="nesting")


def test_a_million_triangles():
    sq = {"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
          "segments": np.array([[0, 1], [1, 2], [2, 3], [3, 0]])}
    m = refinery_mesh.triangulate(sq, "pq30a0.0000009")
    t = m["triangles"]
    assert len(t) >= 1_000_000, len(t)
    p = m["vertices"]
    a = p[t[:, 1]] - p[t[:, 0]]
    b = p[t[:, 2]] - p[t[:, 0]]
    area = 0.5 * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    assert area.min() > 0 and area.max() <= 0.0000009 * (1 + 1e-9)
    assert abs(area.sum() - 1.0) < 1e-9


def test_delaunay_convex_hull_voronoi_as_the_triangle_package():
    import triangle
    pts = np.random.default_rng(7).random((200, 2))
    t = refinery_mesh.delaunay(pts)
    r = triangle.delaunay(pts)
    assert t.dtype == r.dtype and t.shape == r.shape
    assert {tuple(sorted(x)) for x in t.tolist()} == {tuple(sorted(x)) for x in r.tolist()}
    h = refinery_mesh.convex_hull(pts)
    rh = triangle.convex_hull(pts)
    assert h.dtype == rh.dtype and {tuple(sorted(x)) for x in h.tolist()} == {tuple(sorted(x)) for x in rh.tolist()}
    ours = refinery_mesh.voronoi(pts)
    theirs = triangle.voronoi(pts)
    for o, r in zip(ours, theirs):
        assert o.dtype == r.dtype and o.shape == r.shape, (o.dtype, o.shape, r.dtype, r.shape)
    # The same Voronoi vertices (circumcenters of the same triangles), up to order.
    a = np.sort(np.round(ours[0], 9), axis=0)
    b = np.sort(np.round(theirs[0], 9), axis=0)
    assert np.allclose(a, b)
