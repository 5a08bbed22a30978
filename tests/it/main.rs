//! The integration tests, one binary: each module is one area (linking rapier, wgpu, egui and
//! plotters once instead of once per file). `common` holds the helpers they share.

#[cfg(feature = "gui")]
mod app;
#[cfg(feature = "gui")]
mod app_view;
#[cfg(feature = "gui")]
mod app_window;
mod catalogue;
mod charts;
mod classifier;
mod cli;
mod common;
mod controller;
#[cfg(feature = "gui")]
mod demo;
mod determinism;
mod emergence;
mod ensemble;
mod exit_codes;
mod export;
mod full_disk;
mod fuzz;
mod hostile;
mod impulse_joints;
mod inputs;
mod kinematics;
mod mass;
mod mujoco;
mod multibody_mass;
mod one_load;
mod outputs;
mod perturb;
mod premise;
mod provenance;
#[cfg(feature = "gui")]
mod render;
mod schedule;
#[cfg(feature = "gui")]
mod scrub;
mod search;
mod search_order;
mod standing;
mod sweep;
mod tegotae;
mod tools;
mod trust;
#[cfg(feature = "gui")]
mod web;
