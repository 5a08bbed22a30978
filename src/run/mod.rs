//! Headless runs, the layer above the simulation core: one condition with its schedule of
//! parameter changes (`experiment`), the sweep table and its resume and merge rules (`sweep`),
//! running a sweep on worker threads (`sweep_run`), and the same sweep at refined numerics
//! (`convergence`), what made each table (`provenance`), and what happens to a run
//! besides stepping — parameter changes, pushes, a warm start (`script`). Nothing here draws or opens a window.

pub mod convergence;
pub mod experiment;
pub mod merge;
pub mod provenance;
pub mod script;
pub mod sweep;
pub mod sweep_run;
