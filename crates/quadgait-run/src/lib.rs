//! quadgait's headless runs and their files, over `quadgait-core`.
//!
//! - `run`: one condition and its schedule, sweeps and their tables, ensembles, the same sweep at
//!   refined numerics (`run::convergence`), provenance sidecars.
//! - `output`: files — the run CSV's writer and reader, the charts (one file per chart), the robot
//!   for MuJoCo (`mjcf`, `urdf`), the output policy every writer goes through, and with the `clip`
//!   feature animated clips.
//! - `style`: the palette and font that the PNGs and the app's panels share.
//!
//! The second layer of the stack (docs/architecture.md): it uses only `quadgait-core`.

#![warn(missing_docs)]

pub mod output;
pub mod run;
pub mod style;
