//! quadgait's renderer and app, over `quadgait-core` and `quadgait-run`.
//!
//! - `render` (wgpu): draws a [`quadgait_core::sim::Snapshot`] (plain glam poses), all it sees of
//!   a simulation.
//! - `app`: the window, the simulation's worker thread, the egui panels and offscreen capture,
//!   drawn by one frame sequence (`app::ui::compose`).
//!
//! The third layer of the stack (docs/architecture.md).

#![warn(missing_docs)]

pub mod app;
pub mod render;
