//! The one look of every picture quadgait makes: the PNG charts (`output::charts`) and the app's
//! live panels read their font and colours from here, so a saved figure reads like the
//! screen. Plain RGB bytes: each drawing layer converts them to its own colour type.
//!
//! The font is DejaVu Sans (`assets/fonts/`, Bitstream Vera licence), compiled in, so charts never
//! touch the system's fonts and look the same on every machine, and the panels can write θ′, σ′,
//! ω0 and Δφ with any egui build.

use crate::analysis::Gait;

/// The embedded DejaVu Sans.
pub static DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/fonts/DejaVuSans.ttf"
));

/// Each leg's colour in every plot, in the order of `model::Leg::ALL` (LF, LH, RF, RH; the
/// labels are `Leg::label`).
pub const LEG_RGB: [[u8; 3]; 4] = [[220, 60, 50], [40, 150, 60], [50, 100, 220], [200, 140, 20]];

/// Where no gait is maintained.
pub const NO_GAIT_RGB: [u8; 3] = [222, 222, 222];

/// A warning that is not an error (a caveat, a paused run).
pub const CAUTION_RGB: [u8; 3] = [230, 160, 40];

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
