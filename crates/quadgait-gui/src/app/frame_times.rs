//! Where the window's frame time goes (`quadgait --exit-after-frames N --report-frame-times`):
//! each frame's interval and the parts of it measured on the UI thread, reported as medians and
//! 95th percentiles, so a slow frame says which part to look at.

use crate::app::ui::compose::BuildTimes;

/// The parts of a frame, in the order a frame runs them.
pub const PARTS: [&str; 9] = [
    "simulation hand-off",
    "UI build",
    "tessellation",
    "3D scene",
    "texture upload",
    "surface acquire",
    "egui paint",
    "present",
    "recording",
];

/// One frame's parts, ms, in [`PARTS`] order. With the report on, the GPU is waited for after
/// the 3D scene and after egui's paint, so each counts its own rasterising.
pub type FrameParts = [f64; 9];

/// The frames measured so far.
#[derive(Clone, Debug, Default)]
pub struct FrameTimes {
    /// Wall time between consecutive frames, ms.
    pub intervals_ms: Vec<f64>,
    /// Each frame's parts.
    pub parts_ms: Vec<FrameParts>,
}

impl FrameTimes {
    /// Adds one frame's parts.
    pub fn push_parts(
        &mut self,
        handoff_ms: f64,
        build: BuildTimes,
        present_ms: [f64; 3],
        rec_ms: f64,
    ) {
        self.parts_ms.push([
            handoff_ms,
            build.ui_ms,
            build.tessellate_ms,
            build.scene_ms,
            build.upload_ms,
            present_ms[0],
            present_ms[1],
            present_ms[2],
            rec_ms,
        ]);
    }

    /// The median interval, ms (0 before two frames).
    pub fn median_ms(&self) -> f64 {
        quantile(&self.intervals_ms, 0.5)
    }

    /// The report's lines: the frame interval, then each part, as median and 95th percentile.
    pub fn report(&self) -> Vec<String> {
        let mut lines = vec![format!(
            "frame interval: median {:.1} ms, p95 {:.1} ms over {} frames",
            quantile(&self.intervals_ms, 0.5),
            quantile(&self.intervals_ms, 0.95),
            self.intervals_ms.len()
        )];
        for (k, name) in PARTS.iter().enumerate() {
            let v: Vec<f64> = self.parts_ms.iter().map(|p| p[k]).collect();
            lines.push(format!(
                "  {name:<20} median {:6.1} ms, p95 {:6.1} ms",
                quantile(&v, 0.5),
                quantile(&v, 0.95)
            ));
        }
        lines
    }
}

/// The `q` quantile of `v` (nearest rank; 0 for no values).
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = ((q * s.len() as f64).ceil() as usize).clamp(1, s.len());
    s[rank - 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 50.0);
        assert_eq!(quantile(&v, 0.95), 95.0);
        assert_eq!(quantile(&[], 0.5), 0.0);
    }

    #[test]
    fn the_report_names_every_part() {
        let mut t = FrameTimes {
            intervals_ms: vec![10.0, 20.0],
            ..FrameTimes::default()
        };
        t.push_parts(1.0, BuildTimes::default(), [2.0, 3.0, 4.0], 0.0);
        let r = t.report().join("\n");
        for p in PARTS {
            assert!(r.contains(p), "{r}");
        }
        assert!(
            r.contains("median 10.0 ms, p95 20.0 ms over 2 frames"),
            "{r}"
        );
    }
}
