#!/usr/bin/env python3
"""An oracle for refinery's importers that shares no code with them.

    formats_oracle.py SOURCE MESH_PREFIX [--tolerance T]

SOURCE is the SVG, DXF or GeoJSON file as its program wrote it; MESH_PREFIX names the
.node/.ele refinery wrote from it. The source is read again here by other programs' readers
(svgelements for SVG, ezdxf for DXF, json for GeoJSON), its curves sampled finely, and the
drawing's own rule decides what is material at a point:
  SVG      some filled element covers it under its fill-rule (nonzero or evenodd winding);
           with no filled element, even-odd nesting of the closed outlines;
  GeoJSON  some polygon covers it (an odd number of its rings around the point); with no
           polygon (lines and points only), the convex hull of the linework;
  DXF      even-odd nesting: the ray-crossing parity against the closed loops of the linework
           (shapely's polygonize: dangling pieces bound nothing); ends within 1e-7 of the
           drawing's diagonal are one point; with no closed loop, the convex hull.
Then, away from the linework by a margin of 3 flattening tolerances (curves are chords in
the mesh): every triangle's centroid is material, and on a 100 x 100 grid over the drawing a
point is inside the mesh exactly when it is material (so a missed hole, a filled hole or a
lost region all fail). Prints a JSON report; exit 0 when both hold.
"""
import json
import math
import sys

import numpy as np
import shapely
from shapely.geometry import LineString, MultiLineString, Polygon
from shapely.ops import polygonize, unary_union


def winding(ring, x, y):
    """Winding numbers of the closed polygon `ring` around the points (x, y) (arrays)."""
    r = np.asarray(ring, dtype=float)
    a, b = r, np.roll(r, -1, axis=0)
    x = np.asarray(x, dtype=float)[:, None]
    y = np.asarray(y, dtype=float)[:, None]
    side = (b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (x - a[:, 0]) * (b[:, 1] - a[:, 1])
    up = (a[:, 1] <= y) & (b[:, 1] > y) & (side > 0)
    down = (a[:, 1] > y) & (b[:, 1] <= y) & (side < 0)
    return up.sum(axis=1) - down.sum(axis=1)


def parse_length(s, ref):
    if s is None:
        return None
    s = s.strip()
    units = {"px": 1, "mm": 96 / 25.4, "cm": 96 / 2.54, "in": 96, "pt": 96 / 72, "pc": 16}
    for u, k in units.items():
        if s.endswith(u):
            return float(s[: -len(u)]) * k
    if s.endswith("%"):
        return float(s[:-1]) / 100 * ref
    return float(s)


def svg_material(path):
    import xml.etree.ElementTree as ET

    import svgelements as se

    root = ET.parse(path).getroot()
    vb = root.get("viewBox")
    vb = [float(t) for t in vb.replace(",", " ").split()] if vb else None
    # What browsers do not render is not drawn: Inkscape's flowRoot (a draft of SVG 1.2 whose
    # flowRegion holds a plain rect) and elements outside the SVG namespace.
    import io

    tree = ET.parse(path)
    ns = "{http://www.w3.org/2000/svg}"
    for parent in list(tree.iter()):
        for child in list(parent):
            tag = child.tag if isinstance(child.tag, str) else ""
            if tag == ns + "flowRoot" or (tag.startswith("{") and not tag.startswith(ns)):
                parent.remove(child)
    svg = se.SVG.parse(io.StringIO(ET.tostring(tree.getroot(), encoding="unicode")), reify=True)
    W = parse_length(root.get("width"), vb[2] if vb else 100) if root.get("width") else (vb[2] if vb else 100)
    H = parse_length(root.get("height"), vb[3] if vb else 100) if root.get("height") else (vb[3] if vb else 100)
    if vb:
        s = min(W / vb[2], H / vb[3])
        ox = (W - vb[2] * s) / 2 - vb[0] * s
        oy = (H - vb[3] * s) / 2 - vb[1] * s
        to_user = lambda X, Y: ((X - ox) / s, 2 * vb[1] + vb[3] - (Y - oy) / s)
    else:
        to_user = lambda X, Y: (X, H - Y)
    shapes = []
    for e in svg.elements():
        if not isinstance(e, se.Shape):
            continue
        if e.values.get("visibility") == "hidden" or e.values.get("display") == "none":
            continue
        p = se.Path(e)
        p.reify()  # a shape that cannot hold its transform (a skewed rect) keeps it aside
        rings = []
        for sub in p.as_subpaths():
            # Each piece sampled in its own parameter (a Path's npoint needs svgelements'
            # exact arc lengths, which take minutes on large drawings).
            pts = []
            for seg in se.Path(sub):
                if isinstance(seg, se.Move):
                    if not pts:
                        pts.append((seg.end.x, seg.end.y))
                    continue
                if seg.start is None or seg.end is None:
                    continue
                k = 2 if isinstance(seg, (se.Line, se.Close)) else 128
                pts.extend((float(x), float(y)) for x, y in seg.npoint(np.linspace(0, 1, k))[1:])
            if len(pts) < 2:
                continue
            rings.append([to_user(float(x), float(y)) for x, y in pts])
        filled = e.fill is not None and e.fill.value is not None
        rule = e.values.get("fill-rule", "nonzero")
        shapes.append((rings, filled, rule))
    lines = [r for s in shapes for r in s[0] if len(r) >= 2]
    if any(f for _, f, _ in shapes):
        filled = [s for s in shapes if s[1]]

        def material(x, y):
            out = np.zeros(len(x), dtype=bool)
            for rings, _, rule in filled:
                w = sum(winding(r, x, y) for r in rings if len(r) >= 3)
                out |= (w != 0) if rule != "evenodd" else (w % 2 != 0)
            return out

        return material, [r for s in filled for r in s[0]]
    every = np.array([p for l in lines for p in l]) if lines else np.zeros((1, 2))
    diag = float(np.hypot(*(every.max(0) - every.min(0))))
    return nesting(lines, 1e-7 * diag), lines


def join_ends(lines, gap):
    """The polylines with each end moved onto the first of the ends within `gap` of it
    (clusters by a sweep in x; chains of near ends join)."""
    ends = [(l[k][0], l[k][1], i, k) for i, l in enumerate(lines) if len(l) >= 2 for k in (0, -1)]
    ends.sort()
    parent = list(range(len(ends)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a in range(len(ends)):
        b = a + 1
        while b < len(ends) and ends[b][0] - ends[a][0] <= gap:
            if math.hypot(ends[b][0] - ends[a][0], ends[b][1] - ends[a][1]) <= gap:
                parent[find(b)] = find(a)
            b += 1
    out = [list(l) for l in lines]
    for a, (_, _, i, k) in enumerate(ends):
        r = ends[find(a)]
        out[i][k] = (r[0], r[1])
    return out


def nesting(lines, gap):
    """Even-odd nesting of the closed loops the linework makes. CAD pieces meet up to
    rounding (an ARC's end computed from its centre, a LINE's given), so the pieces' ends
    within `gap` of each other (1e-7 of the drawing's diagonal: far below any feature, far
    above rounding) are first made one point."""
    snapped = join_ends(lines, gap)
    faces = list(polygonize(unary_union(MultiLineString([LineString(l) for l in snapped if len(l) >= 2]))))

    if not faces:
        return hull_material(lines)

    def material(x, y):
        return _parity(faces, x, y)

    return material


def hull_material(lines):
    """Lines that bound no area: the domain is their convex hull."""
    hull = shapely.MultiPoint([p for l in lines for p in l]).convex_hull

    def material(x, y):
        return shapely.contains_xy(hull, np.asarray(x), np.asarray(y))

    return material


def _parity(faces, x, y):
    """Even-odd depth of each point among the closed loops: a face's depth is its distance
    in the face-adjacency graph from the unbounded face (computed once per face)."""
    import collections

    union = unary_union(faces)
    outer = union.boundary
    # Faces next to the unbounded face: their boundary shares a piece with the union's.
    n = len(faces)
    depth = [0] * n
    q = collections.deque()
    for i, f in enumerate(faces):
        if f.boundary.intersection(outer).length > 0:
            depth[i] = 1
            q.append(i)
    tree = shapely.STRtree(faces)
    while q:
        i = q.popleft()
        for j in tree.query(faces[i]):
            j = int(j)
            if depth[j] == 0 and faces[i].boundary.intersection(faces[j].boundary).length > 0:
                depth[j] = depth[i] + 1
                q.append(j)
    pts = shapely.points(np.asarray(x), np.asarray(y))
    out = np.zeros(len(pts), dtype=bool)
    hit_p, hit_f = tree.query(pts, predicate="within")
    for p, f in zip(hit_p, hit_f):
        out[p] = depth[f] % 2 == 1
    return out


def geojson_material(path):
    doc = json.load(open(path, encoding="utf-8"))
    polys, lines = [], []

    def geom(g):
        t, c = g.get("type"), g.get("coordinates")
        if t == "Polygon":
            polys.append([r for r in c])
        elif t == "MultiPolygon":
            polys.extend(c)
        elif t in ("LineString",):
            lines.append(c)
        elif t == "MultiLineString":
            lines.extend(c)
        elif t == "GeometryCollection":
            for s in g["geometries"]:
                geom(s)

    if doc["type"] == "FeatureCollection":
        for f in doc["features"]:
            if f.get("geometry"):
                geom(f["geometry"])
    elif doc["type"] == "Feature":
        geom(doc["geometry"])
    else:
        geom(doc)
    rings = [[[(float(p[0]), float(p[1])) for p in r] for r in poly] for poly in polys]
    lines = [[(float(p[0]), float(p[1])) for p in l] for l in lines]
    if not rings:
        return hull_material(lines), lines

    def material(x, y):
        out = np.zeros(len(x), dtype=bool)
        for poly in rings:
            k = sum((winding(r, x, y) != 0).astype(int) for r in poly if len(r) >= 3)
            out |= k % 2 == 1
        return out

    return material, [r for poly in rings for r in poly] + lines


def dxf_material(path, tol):
    import ezdxf
    from ezdxf import path as ezpath

    try:
        doc = ezdxf.readfile(path)
    except ezdxf.DXFError:
        # Old or loosely written files (an AC1003 without a HEADER's y, nameless tables):
        # ezdxf's recovery reader, which repairs the structure and keeps the entities.
        from ezdxf import recover

        doc, _ = recover.readfile(path)
    lines = []

    def take(e):
        t = e.dxftype()
        if t == "INSERT":
            for v in e.virtual_entities():
                take(v)
            return
        if t not in ("LINE", "LWPOLYLINE", "POLYLINE", "ARC", "CIRCLE", "ELLIPSE", "SPLINE"):
            return
        if t == "POLYLINE" and (e.is_poly_face_mesh or e.is_polygon_mesh):
            return
        p = ezpath.make_path(e)
        pts = [(v.x, v.y) for v in p.flattening(tol / 4)]
        if len(pts) >= 2:
            lines.append(pts)

    for e in doc.modelspace():
        take(e)
    return nesting(lines, tol * 1e-4), lines


def main():
    src, prefix = sys.argv[1], sys.argv[2]
    tol_rel = float(sys.argv[sys.argv.index("--tolerance") + 1]) if "--tolerance" in sys.argv else 1e-3
    nodes = np.loadtxt(prefix + ".node", skiprows=1, comments="#", ndmin=2)
    eles = np.loadtxt(prefix + ".ele", skiprows=1, comments="#", ndmin=2).astype(int)
    base = int(nodes[:, 0].min())
    xy = {int(r[0]): (r[1], r[2]) for r in nodes}
    tris = [[xy[int(v)] for v in row[1:4]] for row in eles]
    ext = src.rsplit(".", 1)[-1].lower()
    all_pts = np.array([p for t in tris for p in t])
    diag = float(np.hypot(*(all_pts.max(0) - all_pts.min(0))))
    tol = tol_rel * diag
    if ext == "svg":
        material, lines = svg_material(src)
    elif ext == "dxf":
        material, lines = dxf_material(src, tol)
    else:
        material, lines = geojson_material(src)
    linework = unary_union([LineString(l + [l[0]]) if len(l) >= 3 else LineString(l) for l in lines if len(l) >= 2])
    margin = 3 * tol
    cx = np.array([sum(p[0] for p in t) / 3 for t in tris])
    cy = np.array([sum(p[1] for p in t) / 3 for t in tris])
    far = shapely.distance(linework, shapely.points(cx, cy)) > margin
    bad_centroids = np.nonzero(far & ~material(cx, cy))[0].tolist()
    mesh = unary_union([Polygon(t) for t in tris]).buffer(0)
    every = [p for l in lines for p in l] + [tuple(p) for p in all_pts]
    lo, hi = np.min(every, axis=0), np.max(every, axis=0)
    n = 100
    gx, gy = np.meshgrid(lo[0] + (hi[0] - lo[0]) * (np.arange(n) + 0.5) / n,
                         lo[1] + (hi[1] - lo[1]) * (np.arange(n) + 0.5) / n)
    gx, gy = gx.ravel(), gy.ravel()
    q = shapely.points(gx, gy)
    keep = shapely.distance(linework, q) > margin
    gx, gy, q = gx[keep], gy[keep], q[keep]
    checked = len(gx)
    want = material(gx, gy)
    got = shapely.contains(mesh, q)
    wrong = np.nonzero(want != got)[0]
    mism = [(float(gx[i]), float(gy[i]), bool(want[i])) for i in wrong]
    report = {
        "source": src,
        "triangles": len(tris),
        "centroids_not_material": len(bad_centroids),
        "grid_points": checked,
        "grid_mismatches": len(mism),
        "first_mismatches": mism[:5],
        "mesh_area": mesh.area,
    }
    print(json.dumps(report))
    sys.exit(0 if not bad_centroids and not mism and checked > 0 else 1)


if __name__ == "__main__":
    main()
