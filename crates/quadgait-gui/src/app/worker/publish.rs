//! What the worker tells the UI: the latest snapshot, and what happened since the UI last looked
//! (samples, cycles, events, keyframes, notices), merged into the latest-wins slot.

use super::Instant;
use super::{KEYFRAME_CAP, MAX_PENDING_SAMPLES, Status, Telemetry, WorkerState};

impl WorkerState {
    pub(super) fn publish(&mut self) {
        let now = Instant::now();
        let window = now.duration_since(self.rate_window.0).as_secs_f64();
        if window >= 0.5 {
            // A reset or a resume from an earlier step sets the step index back.
            let steps = self
                .session
                .sim()
                .step_index()
                .saturating_sub(self.rate_window.1);
            let sps = steps as f64 / window;
            self.rates = (sps * self.session.sim().dt_s(), sps);
            self.rate_window = (now, self.session.sim().step_index());
        }
        let status = match (&self.fault, self.paused) {
            (Some(f), _) => Status::Faulted(f.clone()),
            (None, true) => Status::Paused,
            (None, false) => Status::Running,
        };
        self.check_fast_forward();
        let Ok(mut slot) = self.slot.lock() else {
            return;
        };
        let mut samples = std::mem::take(&mut self.pending);
        let mut notices = std::mem::take(&mut self.notices);
        let mut events = self.session.events()[self.events_published..].to_vec();
        self.events_published = self.session.events().len();
        let analyzer = self.session.analyzer();
        let mut cycles = analyzer.cycles()[self.cycles_published..].to_vec();
        let mut keyframes = std::mem::take(&mut self.pending_keyframes);
        self.cycles_published = analyzer.cycles().len();
        if let Some(old) = slot.take()
            && old.run_id == self.run_id
        {
            // The UI has not looked since: keep what it has not seen.
            let mut kept = old.samples;
            kept.append(&mut samples);
            let excess = kept.len().saturating_sub(MAX_PENDING_SAMPLES);
            kept.drain(..excess);
            samples = kept;
            let mut n = old.notices;
            n.append(&mut notices);
            notices = n;
            let mut e = old.events;
            e.append(&mut events);
            events = e;
            let mut c = old.cycles;
            c.append(&mut cycles);
            cycles = c;
            let mut k = old.keyframes;
            k.append(&mut keyframes);
            k.drain(..k.len().saturating_sub(KEYFRAME_CAP));
            keyframes = k;
        }
        *slot = Some(Telemetry {
            run_id: self.run_id,
            snapshot: self.session.sim().snapshot(),
            samples,
            params: self.session.sim().params(),
            status,
            speed: self.speed,
            real_time_factor: if self.running() { self.rates.0 } else { 0.0 },
            steps_per_s: if self.running() { self.rates.1 } else { 0.0 },
            gait: self.current_gait(),
            notices,
            cycles,
            events,
            fast_forward: self.fast_forward_from.is_some(),
            keyframes,
        });
        drop(slot);
        (self.wake)();
    }
}
