//! What the presenter does to the running robot through the worker: a push, a pull with the
//! mouse (grab, drag, release), and fast-forwarding to a maintained gait.

use super::{Ray, Speed, WorkerState};
use quadgait_core::analysis::MAINTAINED_MIN_CYCLES;
use quadgait_core::sim::Push;
use quadgait_run::run::script::RunEvent;

impl WorkerState {
    /// Pushes the body now; the push is logged at the simulation's time.
    pub(super) fn push(&mut self, p: Push) {
        let push = Push {
            at_s: self.session.sim().time_s(),
            ..p
        };
        self.session.sim_mut().start_push(&push);
        self.session.add_event(RunEvent::Push(push));
    }

    /// Grabs what the ray hits, remembering how far along the ray it was.
    pub(super) fn grab(&mut self, ray: Ray) {
        self.grab_depth_m = self
            .session
            .sim_mut()
            .grab(ray.origin_m, ray.direction)
            .map(|hit| (hit - ray.origin_m).length());
    }

    /// Pulls the grabbed point toward the ray, at the grab's depth.
    pub(super) fn drag_to(&mut self, ray: Ray) {
        if let Some(depth) = self.grab_depth_m {
            let target = ray.origin_m + ray.direction.normalize_or_zero() * depth;
            self.session.sim_mut().drag_to(target);
        }
    }

    /// Lets go.
    pub(super) fn release(&mut self) {
        self.session.sim_mut().release();
        self.grab_depth_m = None;
    }

    /// Runs flat out until the gait is maintained (nothing if it already is).
    pub(super) fn fast_forward(&mut self) {
        if self.fast_forward_from.is_none() && !self.gait_maintained() {
            self.fast_forward_from = Some(self.speed);
            self.speed = Speed::Max;
            self.paused = false;
            self.restart_schedule();
        }
    }

    pub(super) fn gait_maintained(&self) -> bool {
        let g = self.current_gait();
        g.gait.is_some() && g.cycles >= MAINTAINED_MIN_CYCLES
    }

    /// Ends a fast-forward once the gait is maintained.
    pub(super) fn check_fast_forward(&mut self) {
        if self.fast_forward_from.is_some() && (self.gait_maintained() || !self.running()) {
            self.speed = self
                .fast_forward_from
                .take()
                .unwrap_or(Speed::RealTime(1.0));
            self.restart_schedule();
        }
    }
}
