"""Quality triangular meshes by Delaunay refinement (Shewchuk 2002), as a drop-in for the
``triangle`` package: ``import refinery_mesh as triangle``.

``triangulate(tri, opts)`` takes the ``triangle`` package's dictionary (``vertices``,
``segments``, ``holes``, ``regions``, ``vertex_markers``, ``segment_markers``,
``vertex_attributes``, and for ``r`` ``triangles``, ``triangle_attributes``,
``triangle_max_area``) and Triangle's switches, and returns its dictionary with the same keys,
dtypes and shapes. The switches say *what* to mesh; *how* is the engine's best (the CLI's
``refinery -pq30``), or the paper's plain Ruppert with ``ruppert=True``. Switches refinery does
not implement raise ``ValueError`` naming them; so does bad input, naming the culprit.
"""
import numpy as _np

from . import _core

__all__ = ["triangulate", "summary", "delaunay", "convex_hull", "voronoi"]
__version__ = "0.1.0"

_INPUT_KEYS = (
    "vertices", "segments", "holes", "regions", "vertex_markers", "segment_markers",
    "vertex_attributes", "triangles", "triangle_attributes", "triangle_max_area",
)


def _rows(tri, key, cols, dtype):
    v = tri.get(key)
    if v is None:
        return _np.zeros((0, cols), dtype=dtype)
    a = _np.asarray(v)
    if a.size == 0:
        return _np.zeros((0, cols), dtype=dtype)
    if a.ndim == 1 and cols == 1:
        a = a.reshape(-1, 1)
    if a.ndim != 2 or (cols and a.shape[1] != cols):
        raise ValueError("%s: expected an array of shape (n, %d), got %s" % (key, cols, a.shape))
    if _np.issubdtype(_np.dtype(dtype), _np.integer):
        if a.dtype.kind == "f":
            if not _np.all(_np.isfinite(a)) or not _np.all(a == _np.round(a)):
                raise ValueError("%s: expected integers" % key)
        elif a.dtype.kind not in "iub":
            raise ValueError("%s: expected integers, got %s" % (key, a.dtype))
        if a.size and (a.max() > 2**31 - 1 or a.min() < -(2**31)):
            raise ValueError("%s: a value beyond 32 bits" % key)
    return _np.ascontiguousarray(a, dtype=dtype)


def _bytes(a, dtype):
    return _np.ascontiguousarray(a, dtype=_np.dtype(dtype).newbyteorder("<")).tobytes()


def _run(tri, opts, ruppert=False, size=None, size_floor=None, holes="given"):
    if not isinstance(tri, dict):
        raise TypeError("triangulate: tri must be a dict with at least 'vertices'")
    unknown = [k for k in tri if k not in _INPUT_KEYS]
    if unknown:
        raise ValueError("unknown key(s) %s (the keys: %s)" % (", ".join(map(repr, unknown)),
                                                               ", ".join(_INPUT_KEYS)))
    if "vertices" not in tri:
        raise ValueError("'vertices' is missing")
    if not isinstance(opts, str):
        raise TypeError("opts must be a string of Triangle's switches")
    if holes not in ("given", "auto"):
        raise ValueError("holes=%r: 'auto' (found from the segments by nesting) or 'given' "
                         "(tri's hole points only)" % (holes,))
    try:
        v = _rows(tri, "vertices", 2, "f8")
    except (TypeError, ValueError) as e:
        raise ValueError("vertices: %s" % e) from None
    att = tri.get("vertex_attributes")
    natt = 0
    if att is not None and _np.asarray(att).size:
        att = _np.asarray(att, dtype="f8")
        if att.ndim == 1:
            att = att.reshape(-1, 1)
        if att.shape[0] != len(v):
            raise ValueError("vertex_attributes: %d rows for %d vertices" % (att.shape[0], len(v)))
        natt = att.shape[1]
        _finite(att, "vertex_attributes")
    else:
        att = _np.zeros((0, 0))
    out = _core.triangulate_arrays(
        "Qz" + opts,
        _bytes(v, "f8"),
        _bytes(_rows(tri, "segments", 2, "i4"), "i4"),
        _bytes(_rows(tri, "holes", 2, "f8"), "f8"),
        _bytes(_rows(tri, "regions", 4, "f8"), "f8"),
        _bytes(_rows(tri, "vertex_markers", 1, "i4"), "i4"),
        _bytes(_rows(tri, "segment_markers", 1, "i4"), "i4"),
        _bytes(att, "f8"),
        natt,
        _bytes(_rows(tri, "triangles", 3, "i4"), "i4"),
        _bytes(_rows(tri, "triangle_attributes", 1, "f8"), "f8"),
        _bytes(_finite(_rows(tri, "triangle_max_area", 1, "f8"), "triangle_max_area"), "f8"),
        ruppert,
        size,
        None if size_floor is None else float(size_floor),
        holes == "auto",
    )
    arrays = {}
    for k, val in out.items():
        if isinstance(val, tuple):
            b, dtype, cols = val
            # The bytearray is the array's own memory (writable, no copy); little-endian,
            # as the machine's (the wheel is for x86-64).
            a = _np.frombuffer(b, dtype=_np.dtype(dtype).newbyteorder("<"))
            if a.dtype != _np.dtype(dtype):
                a = a.astype(dtype)
            arrays[k] = a.reshape(-1, cols)
    return arrays, out["summary"], out["notes"]


def _finite(a, key):
    if a.size and not _np.all(_np.isfinite(a)):
        i = int(_np.argwhere(~_np.isfinite(a))[0][0])
        raise ValueError("%s[%d] is not finite" % (key, i))
    return a


def _warn_unmet(summary):
    # A bound the engine could not meet (an angle no mesh of the input has, a Steiner budget
    # spent): the mesh is returned, and the caller told, as the CLI's summary line tells.
    if not summary.get("outcome", "").startswith("refinement completed"):
        import warnings
        warnings.warn("refinery_mesh: %s" % summary["outcome"], RuntimeWarning, stacklevel=3)


def triangulate(tri, opts="", ruppert=False, *, size=None, size_floor=None, holes="given"):
    """Meshes ``tri`` with Triangle's switches ``opts`` (``"pq30a0.01"``), as the ``triangle``
    package does: returns a dict with ``vertices`` (n, 2) float64, ``vertex_markers`` (n, 1)
    int32, ``triangles`` (t, 3) int32 (``o2``: (t, 6)), and as the switches ask
    ``segments``/``segment_markers`` (``p``, ``c``), ``triangle_attributes`` (``A``),
    ``neighbors`` (``n``), ``edges``/``edge_markers`` (``e``), ``vertex_attributes``, and the
    input's ``holes`` and ``regions`` (``p``). Numbering is from zero (the package's ``z``).

    ``size``: the longest edge wanted at each point, what Triangle's ``-u`` needs a recompiled
    Triangle for: an expression in ``x`` and ``y`` (``"0.02 + 0.1*hypot(x-1, y)"``, the CLI's
    ``--size``) or a callable ``size(x, y) -> float``. A triangle whose edges exceed it at its
    circumcenter is split; it is never followed below ``size_floor`` (default a thousandth of
    the domain's diagonal), so refinement ends. What the callable raises, or a value that is
    not a number, is raised as a ``ValueError`` naming the point.

    ``holes="auto"``: the holes are found from the segments (the faces they enclose at even
    depth of nesting, the CLI's ``--holes=auto``), added to any hole points ``tri`` gives."""
    arrays, s, _ = _run(tri, opts, ruppert, size, size_floor, holes)
    _warn_unmet(s)
    out = {k: arrays[k] for k in ("vertices", "vertex_markers", "triangles") if k in arrays}
    for k in ("triangle_attributes", "neighbors", "segments", "segment_markers", "edges",
              "edge_markers", "vertex_attributes"):
        if k in arrays:
            out[k] = arrays[k]
    if "p" in opts.replace("-", ""):
        for k, cols in (("holes", 2), ("regions", 4)):
            if tri.get(k) is not None and _np.asarray(tri[k]).size:
                out[k] = _rows(tri, k, cols, "f8")
    return out


def summary(tri, opts="", ruppert=False, *, size=None, size_floor=None, holes="given"):
    """``triangulate``'s mesh with the engine's account of it: ``(mesh, summary, notes)``
    (Steiner vertices, smallest and largest angle, triangles still below the bound, why the
    refinement stopped, the size field's floor; the input's repairs as sentences); ``size``,
    ``size_floor`` and ``holes`` as for ``triangulate``."""
    arrays, s, notes = _run(tri, opts, ruppert, size, size_floor, holes)
    return arrays, s, notes


def delaunay(pts):
    """The Delaunay triangulation of ``pts``: triangles (t, 3) int32."""
    return _run({"vertices": pts}, "")[0]["triangles"]


def convex_hull(pts):
    """The convex hull of ``pts``: its edges as segments (s, 2) int32."""
    return _run({"vertices": pts}, "c")[0]["segments"]


def voronoi(pts):
    """The Voronoi diagram of ``pts``: ``(points, edges, ray_origin, ray_direction)`` as the
    ``triangle`` package returns them (points (m, 2) float64; finite edges (k, 2) int32; each
    ray's origin (r,) int32 and direction (r, 2) float64)."""
    a = _run({"vertices": pts}, "v")[0]
    e = a["voronoi_edges"]
    ray = e[:, 1] == -1
    return a["voronoi_vertices"], e[~ray], e[ray][:, 0].copy(), a["voronoi_directions"][ray]
