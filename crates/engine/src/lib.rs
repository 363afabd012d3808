//! Refinery's engine: Delaunay refinement after Shewchuk, *Delaunay refinement algorithms for
//! triangular mesh generation* (2002), as a steppable machine.
//!
//! - [`geometry`]: exact predicates, circumcenters, encroachment (circles and lenses).
//! - [`mesh`]: the engine's own compact triangle mesh and its invariant checks.
//! - [`build`]: the initial constrained Delaunay triangulation (spade) and the domain.
//! - [`cdt`]: walking, Bowyer–Watson cavities, insertion, flips, deletion.
//! - [`refine`]: Ruppert's algorithm (§3, Appendix A) one event at a time, with Chew's rule
//!   (§4), concentric shells and the Terminator (§6), range-restricted splitting and the
//!   interior bound (§7), corner-lopping (§6.1) and off-centers.
//! - [`cluster`]: subsegment clusters (§6.3). [`split`]: shells and legal lengths.
//! - [`lfs`]: the local feature size of a PSLG (§3.2).
//! - [`debug`]: breakpoints, the flow graph, ancestry. [`diagnose`]: why a triangle is still bad.
//! - [`queue`]: the bad-triangle queue (FIFO, heap, the 64 buckets of Appendix A).
//! - [`trace`]: the event stream. [`timeline`]: checkpoints and replay to step back.
//! - [`api`]: one call from arrays and Triangle's switches to a mesh (the npm package and the
//!   Python wheel use it).
//! - [`poly`]: Triangle's `.poly`/`.node`/`.ele` text formats (parsing and writing strings;
//!   the engine itself does no I/O).
//!
//! The engine never panics on user input: bad input is an [`InputError`] naming its culprit,
//! and an unfinished refinement is a [`Summary`] that says why.
//!
//! ```
//! use refinery_engine::{Event, Params, Point, Pslg, Refiner};
//!
//! // An L-shaped domain, refined until no angle is below 30° and no triangle above 0.01.
//! let pslg = Pslg::polygon(&[
//!     Point::new(0.0, 0.0),
//!     Point::new(2.0, 0.0),
//!     Point::new(2.0, 1.0),
//!     Point::new(1.0, 1.0),
//!     Point::new(1.0, 2.0),
//!     Point::new(0.0, 2.0),
//! ]);
//! let params = Params {
//!     min_angle: 30.0,
//!     max_area: Some(0.01),
//!     ..Params::best()
//! };
//! let mut r = Refiner::new(&pslg, params).expect("a valid PSLG");
//! // One insertion at a time, each step an event (what the app shows and explains)...
//! let first = r.step();
//! assert!(!matches!(first, Event::Finished(_)));
//! // ...or all the way.
//! let summary = r.run();
//! assert!(summary.min_angle >= 30.0);
//! assert!(r.mesh().num_triangles() > 300);
//! r.check().expect("a valid constrained Delaunay triangulation");
//! ```
//!
//! [`api::triangulate`] does the same from arrays with Triangle's switches (`"pq30a0.01"`).
#![forbid(unsafe_code)]

pub mod api;
pub mod build;
pub mod cdt;
pub mod cluster;
pub mod debug;
pub mod delete;
pub mod diagnose;
pub mod faces;
pub mod field;
pub mod geometry;
pub mod lfs;
pub mod lop;
pub mod mesh;
pub mod poly;
pub mod pslg;
pub mod queue;
pub mod refine;
pub mod split;
pub mod timeline;
pub mod trace;

pub use geometry::{Encroachment, Point};
pub use mesh::{EdgeId, TriId, VertexId};
pub use pslg::{InputError, InputNote, Pslg, Region};
pub use queue::QueueOrder;
pub use refine::{
    AreaField, InteriorBound, Params, PriorMesh, RadiusRule, Refiner, SteinerBan,
    TerminatorOptions, VertexInfo, VertexKind,
};
pub use timeline::Timeline;
pub use trace::{Event, Stop, Summary};
