//! quadgait's headless runs and their files, over `quadgait-core`. Its modules are a stack of
//! their own, each using only those before it here:
//!
//! - `output`: files — the output policy every writer goes through, writing whole files safely,
//!   the run CSV's writer and reader, the robot for MuJoCo (`mjcf`, `urdf`), and with the `clip`
//!   feature animated clips;
//! - `run`: one condition and its schedule stepped through one `Session`, sweeps and their
//!   tables, ensembles, the same sweep at refined numerics (`run::convergence`), provenance
//!   sidecars;
//! - `charts`: the PNG charts of runs and sweep tables (one file per chart);
//! - `style`: the palette and font that the PNGs and the app's panels share.
//!
//! The second layer of the workspace (docs/architecture.md): it uses only `quadgait-core`.

#![warn(missing_docs)]

pub mod charts;
pub mod output;
pub mod run;
pub mod style;
