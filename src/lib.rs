//! quadgait: the quadruped of Takei et al., "Dynamic simulation of non-programmed gait generation
//! of quadruped robot", whose gaits emerge from one rule — each leg's joints step by θ' once per
//! T' = T1 + N·σ', N being that toe's normal force (Eq. 5–6).
//!
//! The layers are crates, each using only those below it, so a back-edge does not compile
//! (docs/architecture.md describes them and the data flow):
//! - `quadgait-core`: [`model`], [`controller`], [`sim`], [`analysis`] — no rendering, windows or
//!   file writers;
//! - `quadgait-run`: [`run`] (headless runs, sweeps, convergence) and [`output`] (files), with
//!   [`style`];
//! - `quadgait-gui` (the `gui` feature, default on): `render` (wgpu) and `app` (the window);
//! - this crate: [`cli`], the command line over all of it.
//!
//! The modules of the layers below are re-exported here under their own names, so
//! `quadgait::sim::Simulation` is `quadgait_core::sim::Simulation`.

#![warn(missing_docs)]

pub use quadgait_core::{analysis, controller, model, sim};
#[cfg(feature = "gui")]
pub use quadgait_gui::{app, render};
pub use quadgait_run::{charts, output, run, style};

pub mod cli;
