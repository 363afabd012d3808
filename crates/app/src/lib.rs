//! The Refinery app: an egui front end over the engine's event stream. It runs natively
//! (`cargo run -p refinery-app`) and in the browser (wasm, started by [`web::WebHandle`]).
//!
//! Architecture invariant: the app never decides where a vertex goes. It asks the engine's
//! [`refinery_engine::Timeline`] to step and draws what the engine reports.

pub mod animation;
pub mod app;
pub mod authoring;
pub mod canvas;
pub mod colors;
pub mod derived;
pub mod doc;
pub mod embed;
pub mod exercise;
pub mod export;
pub mod files;
pub mod gallery;
pub mod lessons;
pub mod player;
pub mod screen;
pub mod stats;
pub mod store;

#[cfg(target_arch = "wasm32")]
mod a11y;
#[cfg(target_arch = "wasm32")]
mod dpi;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub use app::{Document, RefineryApp};
