//! quadgait's simulation core: the quadruped of Takei et al. and its rule — each leg's joints
//! step by θ' once per T' = T1 + N·σ', N being that toe's normal force (Eq. 5–6).
//!
//! `model` turns the robot config and STL parts into rapier bodies, joints and convex colliders;
//! `sim` steps that world every 10 ms, sensing each toe's normal force and letting `controller`
//! (which sees only its own leg's force) command the servos; each step yields a plain
//! [`sim::StepSample`] that `analysis` turns into phase differences, gaits, episodes and duty
//! factors. Each rule's description (`controller::rule`: its parameters, units, ranges) is what
//! the layers above read to show, parse and check it.
//!
//! This crate is the bottom of the layer stack (docs/architecture.md): it knows nothing of
//! rendering, windows or the files the layers above write.

#![warn(missing_docs)]

pub mod analysis;
pub mod controller;
pub mod model;
pub mod sim;
