//! Headless runs, the layer above the simulation core: one condition (`experiment`) and what
//! happens to it besides stepping — parameter changes, pushes, a warm start (`script`), stepped through one `session`; a sweep's
//! axes, conditions and shards (`plan`), its table with the resume and merge rules (`sweep`,
//! `merge`) read strictly by column name (`table_read`), running it on worker threads (`sweep_run`) as the one writer of its table
//! (`table_lock`), the same sweep at refined numerics
//! (`convergence`), ensembles of seeded starts for chaotic conditions (`ensemble`), and what
//! made each table (`provenance`). Nothing here draws or opens a
//! window.

pub mod convergence;
pub mod ensemble;
pub mod experiment;
pub mod merge;
mod plan;
pub mod premise_columns;
pub mod provenance;
pub mod script;
pub mod session;
pub mod sweep;
mod sweep_error;
pub mod sweep_run;
pub mod table_lock;
pub mod table_read;
