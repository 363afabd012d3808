// Types of refinery-mesh (written with the package, not generated).

/** Numbers: flat, plain or a typed array. */
type Flat = number[] | Float64Array | Float32Array | Int32Array | Uint32Array;
/** Rows of `k` numbers, or the same flat. */
type Rows = Flat | number[][];

/** A PSLG as arrays. Coordinates flat (`[x0, y0, x1, y1, ...]`) or as rows (`[[x0, y0], ...]`).
 *  The keys are camelCase (the Python package's are snake_case). */
export interface MeshInput {
  vertices: Rows;
  /** Pairs of vertex indices (from 0). */
  segments?: Rows;
  /** A point inside each hole. */
  holes?: Rows;
  /** Rows of `[x, y, attribute, maxArea]` (maxArea ≤ 0: none). */
  regions?: Rows;
  vertexMarkers?: Flat;
  segmentMarkers?: Flat;
  /** The same number of attributes per vertex, as rows. */
  vertexAttributes?: Rows;
  /** With `switches: "r..."`: a previous mesh's triangles (triples of vertex indices). */
  triangles?: Rows;
  triangleAttributes?: Flat;
  triangleMaxArea?: Flat;
}

type OnOff = boolean | "true" | "false";

/** Parameters in the project's one vocabulary (the CLI's long options and the widgets'
 *  attributes), plus Triangle's switch string. Unset, the engine's best at 20°: the mesh
 *  `refinery -pq` makes. An unknown name is an error listing the valid ones. */
export interface MeshParams {
  /** Triangle's switches, as its command line (`"pq30a0.01"`): what to mesh and output. */
  switches?: string;
  /** Minimum angle in degrees (Triangle's `q`). */
  angle?: number;
  /** Maximum triangle area (Triangle's `a`), or `"none"`. */
  area?: number | "none";
  /** Most Steiner vertices (Triangle's `S`). */
  budget?: number;
  /** `circles`, `lenses`, `bound-lenses`, `open-circles` or `chew`. */
  encroachment?: "circles" | "lenses" | "bound-lenses" | "open-circles" | "chew";
  /** `on`, `off`, `none` or letters A–F with an optional `+edge` (the Terminator, §6.3). */
  terminator?: string;
  shells?: OnOff;
  "range-restricted"?: OnOff;
  offcenter?: OnOff;
  "corner-lop"?: OnOff;
  mpw?: OnOff;
  "local-shells"?: OnOff;
  presplit?: OnOff;
  "wide-apices"?: OnOff;
  /** Remove free vertices whose deletion leaves every triangle within the bounds (on by default). */
  coarsen?: OnOff;
  /** Triangle's `Y`/`YY`. */
  "no-steiner"?: "off" | "boundary" | "segments";
  queue?: "buckets" | "heap" | "fifo" | "shortest";
  interior?: "off" | "segfree" | "radius";
  "convex-hull"?: OnOff;
  /** An edge-length field: an expression in x and y (`"0.02 + 0.1*hypot(x-1, y)"`) or, with
   *  `refine` (not in a worker), a function. */
  size?: string | ((x: number, y: number) => number);
  /** The smallest length the size field asks for (default 1e-3 of the diagonal), or `"auto"`. */
  "size-floor"?: number | "auto";
  /** `auto`: holes found from the segments (nesting); `given`: the hole points as given. */
  holes?: "auto" | "given";
  /** The paper's plain algorithm instead of the engine's best (the CLI's `--ruppert`). */
  ruppert?: boolean;
  /** The input text's format: `poly`, `svg`, `dxf`, `geojson` (unset: from its first characters). */
  format?: "poly" | "svg" | "dxf" | "geojson";
  /** Curve flattening of drawings, relative to their diagonal (default 0.001). */
  tolerance?: number;
  /** Also return gmsh's `.msh` text (`"4.1"` or `"2.2"`). */
  msh?: "4.1" | "2.2" | boolean;
  /** Also return VTK's `.vtu` text. */
  vtu?: boolean;
  /** Run the mesh's own invariant check (a pass over the mesh) and report it as `check`. */
  check?: boolean;
  /** The older names of `angle`, `area`, `budget`. */
  min_angle?: number;
  max_area?: number;
  max_steiner?: number;
}

export interface Summary {
  steps: number;
  steiner: number;
  min_angle: number;
  max_angle: number;
  bad_remaining: number;
  complete: boolean;
  [key: string]: unknown;
}

export interface MeshResult {
  /** x, y of each vertex: the input's first, in their order. */
  vertices: Float64Array;
  vertexMarkers: Int32Array;
  /** `nodesPerTriangle` indices per triangle, counterclockwise (6 with `o2`: corners, then
   *  the midside nodes opposite them). */
  triangles: Uint32Array;
  nodesPerTriangle: 3 | 6;
  /** With regions and `A` (or `r` with attributes). */
  triangleAttributes?: Float64Array;
  /** Subsegments: pairs of vertex indices, with their markers. */
  segments: Uint32Array;
  segmentMarkers: Int32Array;
  /** With `e`. */
  edges?: Uint32Array;
  edgeMarkers?: Int32Array;
  /** With `n`: three per triangle, the neighbour opposite each corner, -1 for none. */
  neighbors?: Int32Array;
  /** With vertex attributes: `vertexAttributeCount` per vertex, interpolated linearly. */
  vertexAttributes?: Float64Array;
  vertexAttributeCount?: number;
  /** With `v`: the Voronoi dual (edges: pairs, -1 for a ray's far end; directions of rays). */
  voronoi?: { vertices: Float64Array; edges: Int32Array; directions: Float64Array };
  summary: Summary;
  /** Repairs of the input (merged duplicates, split crossings). */
  notes: string[];
  /** With `check: true` (or Triangle's `C`): "ok", or what the mesh's own invariant check
   *  found; otherwise "not checked". */
  check: string;
  refine_ms: number;
  msh?: string;
  vtu?: string;
}

export interface WorkerOptions {
  /** Cancels the run (the worker is stopped; the promise rejects with an AbortError). */
  signal?: AbortSignal;
  /** Called between chunks of steps. */
  onProgress?: (p: { steps: number; vertices: number; triangles: number }) => void;
  /** Steps between progress reports (default 20000). */
  chunk?: number;
}

/** Meshes `input`: a `.poly` text (or an SVG, DXF or GeoJSON text) or arrays. `params` is an
 *  object or a string of Triangle's switches. Throws an `Error` naming the culprit. */
export function refine(input: string | MeshInput, params?: MeshParams | string): MeshResult;

/** `refine` in a worker (a Node worker thread, a browser module worker), so the page stays
 *  responsive; with progress and cancellation. */
export function refineInWorker(
  input: string | MeshInput,
  params?: MeshParams | string,
  options?: WorkerOptions,
): Promise<MeshResult>;

export default refine;
