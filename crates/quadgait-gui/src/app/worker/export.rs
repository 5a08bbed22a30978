//! What the worker writes of its run: "export CSV" in `quadgait run`'s schema with a sidecar
//! that records the robot, the start and every slider move and push, and the slider moves as
//! [`ParamChange`]s.

use super::WorkerState;
use quadgait_core::analysis::DEFAULT_TOLERANCE_RAD;
use quadgait_core::controller::GaitParams;
use quadgait_run::output::RunCsvWriter;
use quadgait_run::run::experiment::ParamChange;
use quadgait_run::run::script::Script;

impl WorkerState {
    /// The run so far in `quadgait run`'s CSV, with a sidecar recording the robot, the start's
    /// parameters and warm start, and every slider move and push at its time.
    pub(super) fn export(&self, path: &std::path::Path) -> anyhow::Result<u64> {
        let mut w = RunCsvWriter::create(path, DEFAULT_TOLERANCE_RAD)?;
        for s in &self.history {
            w.write(s)?;
        }
        w.flush()?;
        let mut p = self.provenance.clone();
        let start = self.start_params;
        p.set("theta_deg", start.theta_deg);
        p.set("t1_ms", start.t1_ms);
        p.set("sigma_ms_per_n", start.sigma_ms_per_n);
        p.set("duration_s", self.session.sim().time_s());
        let script = Script {
            events: self.session.events().to_vec(),
            warm_start_s: self.session.script().warm_start_s,
        };
        script.write_into(&mut p);
        p.write_for(path)?;
        Ok(w.rows())
    }
}

/// The slider move from `old` to `new` at `at_s`, naming only what changed (none if nothing did).
pub(super) fn change_between(at_s: f64, old: GaitParams, new: GaitParams) -> Option<ParamChange> {
    let moved = |a: f64, b: f64| (a != b).then_some(b);
    let change = ParamChange {
        at_s,
        theta_deg: moved(old.theta_deg, new.theta_deg),
        t1_ms: moved(old.t1_ms, new.t1_ms),
        sigma_ms_per_n: moved(old.sigma_ms_per_n, new.sigma_ms_per_n),
    };
    (change.theta_deg.is_some() || change.t1_ms.is_some() || change.sigma_ms_per_n.is_some())
        .then_some(change)
}
