//! quadgait: the quadruped of Takei et al., "Dynamic simulation of non-programmed gait generation
//! of quadruped robot", whose gaits emerge from one rule — each leg's joints step by θ' once per
//! T' = T1 + N·σ', N being that toe's normal force (Eq. 5–6).
//!
//! The modules are the layer stack, each using only those before it here:
//! - core: `model` turns the robot config and STL parts into rapier bodies, joints and convex
//!   colliders; `sim` steps that world every 10 ms, sensing each toe's normal force and letting
//!   `controller` (which sees only its own leg's force) command the servos; each step yields a
//!   plain [`sim::StepSample`] that `analysis` turns into phase differences, gaits, episodes and
//!   duty factors. Each rule's description (`controller::rule`: its parameters, units, ranges)
//!   is what the layers above read to show, parse and check it. The core knows nothing of
//!   rendering or windows.
//! - `run`: headless runs — one condition and its schedule, sweeps and their tables, the same
//!   sweep at refined numerics (`run::convergence`).
//! - `output`: files — the run CSV's writer and reader, the charts (one file per chart), the
//!   robot for MuJoCo (`mjcf`, `urdf`); `style` holds the palette and font that the PNGs and the
//!   app's panels share.
//! - `render` (wgpu): draws a [`sim::Snapshot`] (plain glam poses), all it sees of a simulation.
//! - `app`: the window, the simulation's worker thread, the egui panels and offscreen capture,
//!   drawn by one frame sequence (`app::ui::compose`).
//! - `cli`: the command line over all of it.
//!
//! `render` and `app` are the `gui` feature (default on): without it the crate builds the
//! headless commands only.

#![warn(missing_docs)]

pub mod analysis;
#[cfg(feature = "gui")]
pub mod app;
pub mod cli;
pub mod controller;
pub mod model;
pub mod output;
#[cfg(feature = "gui")]
pub mod render;
pub mod run;
pub mod sim;
pub mod style;
