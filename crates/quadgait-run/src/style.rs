//! The one look of every picture quadgait makes: the PNG charts (`charts`) and the app's
//! live panels read their font and colours from here, so a saved figure reads like the
//! screen. Plain RGB bytes: each drawing layer converts them to its own colour type.
//!
//! The font is DejaVu Sans (`assets/fonts/`, Bitstream Vera licence), compiled in, so charts never
//! touch the system's fonts and look the same on every machine, and the panels can write θ′, σ′,
//! ω0 and Δφ with any egui build.

use quadgait_core::analysis::{Cycle, Gait};

/// The embedded DejaVu Sans.
pub static DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fonts/DejaVuSans.ttf"
));

/// Each leg's colour in every plot, in the order of `model::Leg::ALL` (LF, LH, RF, RH; the
/// labels are `Leg::label`).
pub const LEG_RGB: [[u8; 3]; 4] = [[220, 60, 50], [40, 150, 60], [50, 100, 220], [200, 140, 20]];

/// Where no gait is maintained.
pub const NO_GAIT_RGB: [u8; 3] = [222, 222, 222];

/// A swing toe on the floor (the rule's premise broken): the footfall diagrams draw it as a
/// white core inside the stance bar, visible on the app's coloured bars and the PNG's dark ones.
pub const SWING_TOUCH_RGB: [u8; 3] = [255, 255, 255];

/// A warning that is not an error (a caveat, a paused run).
pub const CAUTION_RGB: [u8; 3] = [230, 160, 40];

/// A fall (the body tipped over): the gait band, the gait label and the status bar.
pub const FELL_RGB: [u8; 3] = [214, 39, 40];

/// Outside forces — the push and pull arrows, the push marks — in a colour no gait uses.
pub const FORCE_RGB: [u8; 3] = [200, 30, 160];

/// The marks of parameter changes.
pub const CHANGE_MARK_RGB: [u8; 3] = [90, 90, 90];

/// The fixed colour of a gait in every chart and panel (`None`: no gait maintained).
pub fn gait_rgb(gait: Option<Gait>) -> [u8; 3] {
    match gait {
        Some(Gait::Walk) => [31, 119, 180],
        Some(Gait::Trot) => [255, 127, 14],
        Some(Gait::Pace) => [44, 160, 44],
        Some(Gait::Bound) => [148, 103, 189],
        Some(Gait::Pronk) => [140, 86, 75],
        Some(Gait::DiagonalWalk) => [23, 190, 207],
        None => NO_GAIT_RGB,
    }
}

/// A gait's name for labels ("diagonal walk" rather than the CSV's "diagonal_walk").
pub fn gait_label(gait: Gait) -> String {
    gait.name().replace('_', " ")
}

/// A stretch of the gait band drawn under the Δφ plots: LF cycles back to back with one
/// classification (each cycle's own gait, not only maintained ones), in [`gait_rgb`]'s colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandSegment {
    /// Start of its first cycle, s.
    pub start_s: f64,
    /// End of its last cycle, s.
    pub end_s: f64,
    /// The cycles' gait (`None`: matched none).
    pub gait: Option<Gait>,
}

impl BandSegment {
    /// Its colour.
    pub fn rgb(&self) -> [u8; 3] {
        gait_rgb(self.gait)
    }
}

/// The gait band of `cycles` (in time order): one segment per cycle, merged with the previous
/// one where it continues it with the same gait, so a long run draws a few shapes, not thousands.
pub fn gait_band(cycles: &[Cycle]) -> Vec<BandSegment> {
    let mut band: Vec<BandSegment> = Vec::new();
    for c in cycles {
        match band.last_mut() {
            Some(last) if last.gait == c.gait && (c.start_s - last.end_s).abs() < 1e-9 => {
                last.end_s = c.end_s;
            }
            _ => band.push(BandSegment {
                start_s: c.start_s,
                end_s: c.end_s,
                gait: c.gait,
            }),
        }
    }
    band
}
