// A consumer of refinery-mesh's declarations: `tsc --noEmit` must accept this and reject
// misuse (the @ts-expect-error lines fail the check if they stop being errors).
import { refine, refineInWorker, type MeshResult, type MeshInput } from "refinery-mesh";

const input: MeshInput = {
  vertices: [[0, 0], [1, 0], [1, 1], [0, 1]],
  segments: new Uint32Array([0, 1, 1, 2, 2, 3, 3, 0]),
  segmentMarkers: [1, 2, 3, 4],
};
const m: MeshResult = refine(input, { angle: 30, area: 0.01, switches: "pq30" });
const xs: Float64Array = m.vertices;
const tris: Uint32Array = m.triangles;
const marks: Int32Array = m.segmentMarkers;
const n: 3 | 6 = m.nodesPerTriangle;
const ok: boolean = m.summary.complete;
const poly: MeshResult = refine("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n", "pq");
async function later(signal: AbortSignal): Promise<number> {
  const r = await refineInWorker(input, { angle: 25 }, { signal, onProgress: (p) => p.triangles });
  return r.triangles.length + xs.length + tris.length + marks.length + n + (ok ? 1 : 0) + poly.vertices.length;
}
void later;
// @ts-expect-error: vertices are required
refine({ segments: [[0, 1]] });
// @ts-expect-error: a misspelt parameter is caught
refine(input, { angel: 30 });
// @ts-expect-error: an encroachment rule that does not exist
refine(input, { encroachment: "ellipses" });
// @ts-expect-error: the result's triangles are not a number[]
const wrong: number[] = m.triangles;
void wrong;
