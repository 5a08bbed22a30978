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
// On wasm32 (the web build) a file or a child's pipe has no `Drop` of its own; the explicit drops
// that close them early on every other target are then no-ops, which is fine.
#![cfg_attr(target_arch = "wasm32", allow(clippy::drop_non_drop))]

// plotters draws into files, which a wasm32 page has not (its bitmap backend is not built there);
// the web build uses only the style and the runs' types.
#[cfg(not(target_arch = "wasm32"))]
pub mod charts;
pub mod output;
pub mod run;
pub mod style;
