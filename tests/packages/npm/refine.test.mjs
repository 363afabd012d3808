// The npm package as installed (npm install of its `npm pack` tarball into a fresh project,
// outside the workspace): .poly text and arrays, markers, holes, regions, errors, a worker
// run with progress and one cancelled, 1e6 triangles, and the CLI's default mesh vertex for
// vertex. Every mesh is judged by geometry computed here.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { createRequire } from "node:module";
import { refine, refineInWorker } from "refinery-mesh";

const SHARED = process.env.REFINERY_SHARED;
const CLI = process.env.REFINERY_CLI;

/** Areas (positive = counterclockwise) and the smallest angle of a mesh, computed here. */
function geometry(m) {
  const v = m.vertices, t = m.triangles, k = m.nodesPerTriangle;
  let total = 0, minArea = Infinity, minAngle = 180;
  for (let i = 0; i < t.length; i += k) {
    const [a, b, c] = [t[i], t[i + 1], t[i + 2]].map((j) => [v[2 * j], v[2 * j + 1]]);
    const area = ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2;
    total += area;
    minArea = Math.min(minArea, area);
    for (const [p, q, s] of [[a, b, c], [b, c, a], [c, a, b]]) {
      const u = [q[0] - p[0], q[1] - p[1]], w = [s[0] - p[0], s[1] - p[1]];
      const cos = (u[0] * w[0] + u[1] * w[1]) / Math.hypot(...u) / Math.hypot(...w);
      minAngle = Math.min(minAngle, (Math.acos(Math.max(-1, Math.min(1, cos))) * 180) / Math.PI);
    }
  }
  return { total, minArea, minAngle, count: t.length / k };
}

const SQUARE = {
  vertices: [[0, 0], [1, 0], [1, 1], [0, 1]],
  segments: [[0, 1], [1, 2], [2, 3], [3, 0]],
};

test("installed from the tarball, not the workspace", () => {
  const require = createRequire(import.meta.url);
  const where = require.resolve("refinery-mesh/package.json");
  assert.ok(where.includes(`${path.sep}node_modules${path.sep}refinery-mesh`), where);
  assert.ok(!where.startsWith(process.env.REFINERY_ROOT), where);
});

test("a .poly text meshes to the bound, its area kept", () => {
  // An L of area 3 (Triangle's format, numbered from 1).
  const poly = "6 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 1 1\n5 1 2\n6 0 2\n6 0\n" +
    "1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 1\n0\n";
  const m = refine(poly, { angle: 30, area: 0.01, check: true });
  const g = geometry(m);
  assert.equal(m.check, "ok");
  assert.ok(g.minAngle >= 30 - 1e-9, `smallest angle ${g.minAngle}`);
  assert.ok(g.minArea > 0, "counterclockwise");
  assert.ok(Math.abs(g.total - 3) < 1e-9, `area ${g.total}`);
  assert.ok(g.count >= 300, `${g.count} triangles`);
  assert.ok(m.summary.complete);
});

test("arrays as rows or flat typed arrays give the same mesh; markers ride on the subsegments", () => {
  const rows = refine({ ...SQUARE, segmentMarkers: [5, 6, 7, 8] }, { angle: 30, area: 0.005 });
  const flat = refine({
    vertices: new Float64Array([0, 0, 1, 0, 1, 1, 0, 1]),
    segments: new Uint32Array([0, 1, 1, 2, 2, 3, 3, 0]),
    segmentMarkers: new Int32Array([5, 6, 7, 8]),
  }, { angle: 30, area: 0.005 });
  assert.deepEqual(Array.from(rows.vertices), Array.from(flat.vertices));
  assert.deepEqual(Array.from(rows.triangles), Array.from(flat.triangles));
  // Each subsegment's marker is the marker of the side it lies on, computed here.
  const v = rows.vertices, s = rows.segments;
  const side = (x, y) => (y === 0 ? 5 : x === 1 ? 6 : y === 1 ? 7 : x === 0 ? 8 : 0);
  assert.ok(s.length / 2 >= 16, `${s.length / 2} subsegments`);
  for (let i = 0; i < s.length; i += 2) {
    const [x, y] = [(v[2 * s[i]] + v[2 * s[i + 1]]) / 2, (v[2 * s[i] + 1] + v[2 * s[i + 1] + 1]) / 2];
    assert.equal(rows.segmentMarkers[i / 2], side(x, y), `subsegment at (${x}, ${y})`);
  }
  // A vertex added on a side carries its marker; interior ones 0.
  for (let j = 4; j < v.length / 2; j++) {
    const want = side(v[2 * j], v[2 * j + 1]);
    assert.equal(rows.vertexMarkers[j], want, `vertex ${j} at (${v[2 * j]}, ${v[2 * j + 1]})`);
  }
});

test("a hole stays empty and a region's attribute reaches its triangles", () => {
  const input = {
    vertices: [[0, 0], [3, 0], [3, 1], [0, 1], [1, 0.25], [2, 0.25], [2, 0.75], [1, 0.75]],
    segments: [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]],
    holes: [[1.5, 0.5]],
  };
  const m = refine(input, { angle: 25, area: 0.01 });
  const g = geometry(m);
  assert.ok(Math.abs(g.total - (3 - 0.5)) < 1e-9, `area ${g.total}`);
  const v = m.vertices, t = m.triangles;
  for (let i = 0; i < t.length; i += 3) {
    const cx = (v[2 * t[i]] + v[2 * t[i + 1]] + v[2 * t[i + 2]]) / 3;
    const cy = (v[2 * t[i] + 1] + v[2 * t[i + 1] + 1] + v[2 * t[i + 2] + 1]) / 3;
    assert.ok(!(cx > 1 && cx < 2 && cy > 0.25 && cy < 0.75), `a triangle in the hole at ${cx}, ${cy}`);
  }
  // Two regions split by a segment, with Triangle's switches (A: attributes).
  const two = refine({
    vertices: [[0, 0], [1, 0], [2, 0], [2, 1], [1, 1], [0, 1]],
    segments: [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]],
    regions: [[0.5, 0.5, 7, 0], [1.5, 0.5, 9, 0]],
  }, "pq30a0.01A");
  assert.equal(two.triangleAttributes.length, two.triangles.length / 3);
  for (let i = 0; i < two.triangles.length; i += 3) {
    const cx = [0, 1, 2].reduce((s, k) => s + two.vertices[2 * two.triangles[i + k]], 0) / 3;
    assert.equal(two.triangleAttributes[i / 3], cx < 1 ? 7 : 9);
  }
});

test("Triangle's switches: edges, neighbours, o2, the Voronoi dual; unknown ones are errors", () => {
  const m = refine(SQUARE, "pq30a0.01envo2");
  const n = m.triangles.length / 6;
  assert.equal(m.nodesPerTriangle, 6);
  assert.equal(m.neighbors.length, 3 * n);
  // Euler for a disc: E = V + T - 1 (the corner vertices and the midside nodes apart).
  const corners = new Set(Array.from(m.triangles).filter((_, i) => i % 6 < 3)).size;
  assert.equal(m.edges.length / 2, corners + n - 1);
  assert.equal(m.voronoi.vertices.length / 2, n);
  assert.throws(() => refine(SQUARE, "pqF"), /-F is not implemented/);
  assert.throws(() => refine(SQUARE, "pqk"), /unknown switch -k/);
});

test("errors are Errors that name the culprit, and the module goes on", () => {
  assert.throws(() => refine({ vertices: [[0, 0], [1, 0], [0, 1]], segments: [[0, 9]] }),
    (e) => e instanceof Error && /segment 0 refers to vertex 9/.test(e.message));
  assert.throws(() => refine({ vertices: [[0, 0], [1, 0], [0, NaN]] }),
    (e) => e instanceof Error && /vertices\[2\]: NaN/.test(e.message));
  assert.throws(() => refine("3 2 0 0\n1 0 0\n2 1 0\n3 0 nan\n0 0\n0\n"),
    (e) => e instanceof Error && /vertex 2|line 4/.test(e.message));
  assert.throws(() => refine(SQUARE, { angel: 30 }), /angle, area/);
  assert.throws(() => refine(SQUARE, { angle: 75 }), /angle/);
  assert.throws(() => refine({ vertices: [[0, 0]], segmentz: [] }), /unknown key 'segmentz'/);
  assert.throws(() => refine({ vertices: [[0, 0], [1, 0], [0, 1]], segments: [[0, -1]] }), /segments\[0\]/);
  assert.throws(() => refine(42), /input/);
  assert.equal(refine(SQUARE, "pq20C").check, "ok");
  assert.equal(refine(SQUARE, { angle: 20 }).check, "not checked");
});

test("typed arrays are checked as plain ones; duplicates keep their indices", () => {
  const sq = new Float64Array([0, 0, 1, 0, 1, 1, 0, 1]);
  assert.throws(() => refine({ vertices: sq, segments: new Float64Array([0, 1, 1, 2, 2, 3, 3, NaN]) }),
    /segments\[7\]/);
  assert.throws(() => refine({ vertices: sq, segments: new Float64Array([0, 1, 1, 2, 2, 3, 3, 0.5]) }),
    /segments\[7\]/);
  assert.throws(() => refine({ vertices: sq, segments: new Int32Array([0, 1, 1, 2, 2, 3, 3, -1]) }),
    /segments\[7\]: -1 is not a vertex index/);
  assert.throws(() => refine({ vertices: sq, segmentMarkers: new Float64Array([1.5]) }), /segmentMarkers\[0\]/);
  assert.throws(() => refine({ vertices: new Float64Array([0, 0, 1, NaN, 0, 1]) }), /vertices\[3\]/);
  assert.throws(() => refine(SQUARE, { area: NaN }), /area is NaN/);
  // Vertex 4 repeats vertex 0: vertex 5 stays vertex 5, the duplicate in no triangle.
  const m = refine({ vertices: [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0], [0.5, 0.5]], vertexMarkers: [0, 0, 0, 0, 0, 7] }, "");
  assert.deepEqual(Array.from(m.vertices.slice(0, 12)), [0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 0.5, 0.5]);
  assert.equal(m.vertexMarkers[5], 7);
  assert.ok(!Array.from(m.triangles).includes(4));
});

test("a million triangles, memory growing as needed", () => {
  const m = refine(SQUARE, { angle: 20, area: 9e-7 });
  const g = geometry(m);
  assert.ok(g.count >= 1_000_000, `${g.count} triangles`);
  assert.ok(g.minArea > 0 && Math.abs(g.total - 1) < 1e-9);
  assert.ok(g.minAngle >= 20 - 1e-9, `${g.minAngle}`);
});

test("in a worker: progress, the same mesh, and a cancelled run", async () => {
  let reports = 0;
  const w = await refineInWorker(SQUARE, { angle: 30, area: 1e-4 }, { onProgress: () => reports++, chunk: 500 });
  const here = refine(SQUARE, { angle: 30, area: 1e-4 });
  assert.deepEqual(Array.from(w.vertices), Array.from(here.vertices));
  assert.ok(reports >= 3, `${reports} progress reports`);
  const ac = new AbortController();
  let last = null;
  const run = refineInWorker(SQUARE, { angle: 30, area: 1e-7 }, {
    signal: ac.signal, chunk: 2000,
    onProgress: (p) => { last = p; if (p.steps >= 20000) ac.abort(); },
  });
  await assert.rejects(run, (e) => e.name === "AbortError");
  // Stopped midway: the full run makes about 2.2e7 triangles' worth of steps.
  assert.ok(last && last.steps >= 20000 && last.steps < 40000, JSON.stringify(last));
  await assert.rejects(refineInWorker(null), /input: a \.poly text/);
  assert.deepEqual(Array.from((await refineInWorker(SQUARE, { angle: 30, chunk: 100 })).vertices),
    Array.from(refine(SQUARE, { angle: 30 }).vertices));
});

const REAL = ["cdt_capital_A", "tnet_superior", "geo_nl_zones", "oscad_ex009_plate"];

test("given only an angle: the CLI's default mesh, vertex for vertex", () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "refinery-npm-cli-"));
  for (const name of REAL) {
    const text = fs.readFileSync(path.join(SHARED, "real-inputs", `${name}.poly`), "utf8");
    fs.writeFileSync(path.join(dir, `${name}.poly`), text);
    execFileSync(CLI, ["-Q", "-pq30", path.join(dir, `${name}.poly`)]);
    const node = fs.readFileSync(path.join(dir, `${name}.1.node`), "utf8").split("\n")
      .map((l) => l.split("#")[0].trim()).filter(Boolean);
    const n = Number(node[0].split(/\s+/)[0]);
    const want = [];
    for (const l of node.slice(1, 1 + n)) {
      const [, x, y] = l.split(/\s+/);
      want.push(Number(x), Number(y));
    }
    const m = refine(text, { angle: 30 });
    assert.equal(m.vertices.length, want.length, name);
    assert.deepEqual(Array.from(m.vertices), want, `${name}: the vertices differ`);
    const ele = fs.readFileSync(path.join(dir, `${name}.1.ele`), "utf8").split("\n")
      .map((l) => l.split("#")[0].trim()).filter(Boolean);
    const base = Number(node[1].split(/\s+/)[0]);
    const tris = ele.slice(1).flatMap((l) => l.split(/\s+/).slice(1, 4).map((x) => Number(x) - base));
    assert.deepEqual(Array.from(m.triangles), tris, `${name}: the triangles differ`);
  }
});
