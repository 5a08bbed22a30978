//! quadgait: the quadruped of Takei et al., "Dynamic simulation of non-programmed gait generation
//! of quadruped robot", whose gaits emerge from one rule — each leg's joints step by θ' once per
//! T' = T1 + N·σ', N being that toe's normal force (Eq. 5–6).
//!
//! Data flow: `model` turns the robot config and STL parts into rapier bodies, joints and convex
//! colliders; `sim` steps that world every 10 ms, sensing each toe's normal force and letting
//! `controller` (which sees only its own leg's force) command the servos; each step yields a plain
//! [`sim::StepSample`] that `analysis` turns into phase differences, gaits, episodes and duty
//! factors, and `output` streams to CSV. A [`sim::Snapshot`] (plain glam poses) is all that `render`
//! (wgpu) sees of a simulation; `capture` draws it offscreen. The `cli` runs all of it headless.
//! The simulation core (model, controller, sim, analysis) knows nothing of rendering or windows;
//! `convergence` reruns a sweep at refined numerics, `output` also writes the robot for MuJoCo
//! (`mjcf`, `urdf`). The window, renderer, capture and panels (`app`, `render`, `capture`, `ui`,
//! `worker`) are the `gui` feature (default on): without it the crate builds the headless
//! commands only.

#![warn(missing_docs)]

pub mod analysis;
#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "gui")]
pub mod capture;
pub mod cli;
pub mod controller;
pub mod convergence;
pub mod experiment;
pub mod model;
pub mod output;
#[cfg(feature = "gui")]
pub mod render;
pub mod sim;
pub mod sweep;
pub mod sweep_run;
#[cfg(feature = "gui")]
pub mod ui;
#[cfg(feature = "gui")]
pub mod worker;
