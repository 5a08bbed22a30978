//! A plot's data drawn into an image at the plot's own pixel size, on the plot's background, and
//! put under its axes and grid as an underlay. A software rasteriser (lavapipe, SwiftShader) pays
//! about a microsecond per triangle, so a whole run's envelopes — thousands of one-column
//! rectangles per series — cost more than the rest of the window; filled into pixels on the CPU
//! they cost a fill and one upload, and no upload at all while the data and the view stay.

use std::sync::Arc;

use egui::{Color32, ColorImage};
use egui_plot::PlotMemory;

use super::underlay::{RectPx, Underlay, UnderlaySource};

/// Pixels in plot units: a time axis `x` and a value axis `y` over an image of `size_px`.
pub struct Canvas {
    size_px: [usize; 2],
    x: (f64, f64),
    y: (f64, f64),
    pixels: Vec<Color32>,
}

impl Canvas {
    /// A canvas of `size_px` (width, height) filled with `background`, showing `x` × `y` in
    /// plot units.
    pub fn new(size_px: [usize; 2], x: (f64, f64), y: (f64, f64), background: Color32) -> Self {
        Canvas {
            size_px,
            x,
            y,
            pixels: vec![background; size_px[0] * size_px[1]],
        }
    }

    fn col(&self, x: f64) -> f64 {
        (x - self.x.0) / (self.x.1 - self.x.0) * self.size_px[0] as f64
    }

    fn row(&self, y: f64) -> f64 {
        (self.y.1 - y) / (self.y.1 - self.y.0) * self.size_px[1] as f64
    }

    /// Fills the plot-unit rectangle `[x0, x1, y0, y1]` with `colour`, grown about its centre to
    /// at least `min_px` pixels each way so a single sample shows.
    pub fn fill_rect(&mut self, r: [f64; 4], colour: Color32, min_px: f64) {
        let (c0, c1) = grown(self.col(r[0]), self.col(r[1]), min_px);
        let (r0, r1) = grown(self.row(r[3]), self.row(r[2]), min_px);
        let [w, h] = self.size_px;
        let clamp = |v: f64, n: usize| v.round().clamp(0.0, n as f64) as usize;
        let (c0, c1, r0, r1) = (clamp(c0, w), clamp(c1, w), clamp(r0, h), clamp(r1, h));
        for row in r0..r1 {
            self.pixels[row * w + c0..row * w + c1].fill(colour);
        }
    }

    /// A series drawn as a line through per-column ranges `env` over `cols` columns of the
    /// canvas's time axis: each column spans its own range and reaches to its neighbour's, so
    /// the line has no gaps, `width_px` thick.
    pub fn envelope_line(
        &mut self,
        columns: super::envelope::Columns,
        env: &[Option<(f64, f64)>],
        colour: Color32,
        width_px: f64,
    ) {
        let mut last: Option<(f64, f64)> = None;
        for (k, e) in env.iter().enumerate() {
            let Some((lo, hi)) = *e else {
                last = None;
                continue;
            };
            let (lo_join, hi_join) = last.map_or((lo, hi), |(plo, phi)| (lo.min(phi), hi.max(plo)));
            let (a, b) = columns.span_s(k);
            self.fill_rect([a, b, lo_join, hi_join], colour, width_px);
            last = Some((lo, hi));
        }
    }

    fn into_image(self) -> ColorImage {
        ColorImage::new(self.size_px, self.pixels)
    }
}

/// `(a, b)` widened about its middle to at least `min` wide.
fn grown(a: f64, b: f64, min: f64) -> (f64, f64) {
    let (a, b) = (a.min(b), a.max(b));
    if b - a >= min {
        (a, b)
    } else {
        let mid = 0.5 * (a + b);
        (mid - 0.5 * min, mid + 0.5 * min)
    }
}

/// What a plot's image was drawn from: while it stays the same, the image is reused.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerKey {
    /// Samples in the history.
    pub samples: usize,
    /// The time axis, s.
    pub x_s: (f64, f64),
    /// The image's size, pixels.
    pub size_px: [usize; 2],
    /// The series shown (the legend can hide any).
    pub shown: Vec<bool>,
}

/// One plot's data image, what it was drawn from, and the underlay slot it is shown through.
pub struct DataLayer {
    slot: usize,
    version: u64,
    drawn: Option<(LayerKey, Arc<ColorImage>)>,
}

/// The size in physical pixels of plot `id`'s data area in the last frame (`None` before its
/// first), and whether each of `names` is shown (not hidden in its legend).
pub fn last_frame(
    ctx: &egui::Context,
    id: egui::Id,
    names: &[&str],
) -> (Option<[usize; 2]>, Vec<bool>) {
    let Some(mem) = PlotMemory::load(ctx, id) else {
        return (None, vec![true; names.len()]);
    };
    let frame = *mem.transform().frame();
    let ppp = ctx.pixels_per_point();
    let size = [
        (frame.width() * ppp).round() as usize,
        (frame.height() * ppp).round() as usize,
    ];
    let shown = names
        .iter()
        .map(|n| !mem.hidden_items.contains(&egui_plot::ItemId::new(*n)))
        .collect();
    (size.iter().all(|&n| n > 0).then_some(size), shown)
}

impl DataLayer {
    /// A layer shown through underlay slot `slot` (one per plot).
    pub fn new(slot: usize) -> Self {
        DataLayer {
            slot,
            version: 0,
            drawn: None,
        }
    }

    /// The image for `key` over the value axis `y`, on `background`, redrawn by `draw` only
    /// when the key changed: the plot's data, to put under its axes and grid at `frame`.
    pub fn underlay(
        &mut self,
        key: LayerKey,
        y: (f64, f64),
        background: Color32,
        draw: impl FnOnce(&mut Canvas),
        frame: egui::Rect,
        pixels_per_point: f32,
    ) -> Underlay {
        let image = match &self.drawn {
            Some((drawn_key, image)) if *drawn_key == key => image.clone(),
            _ => {
                let mut canvas = Canvas::new(key.size_px, key.x_s, y, background);
                draw(&mut canvas);
                self.version += 1;
                let image = Arc::new(canvas.into_image());
                self.drawn = Some((key, image.clone()));
                image
            }
        };
        Underlay {
            rect_px: RectPx::from_points(frame, pixels_per_point),
            source: UnderlaySource::Image {
                slot: self.slot,
                version: self.version,
                image,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rect_fills_its_pixels_and_no_others() {
        let mut c = Canvas::new([10, 10], (0.0, 10.0), (0.0, 10.0), Color32::TRANSPARENT);
        c.fill_rect([2.0, 4.0, 0.0, 5.0], Color32::RED, 1.0);
        let filled: Vec<(usize, usize)> = (0..100)
            .filter(|&i| c.pixels[i] == Color32::RED)
            .map(|i| (i % 10, i / 10))
            .collect();
        assert_eq!(filled.len(), 2 * 5, "{filled:?}");
        // Columns 2–3; the bottom half of the image (value 0–5 is rows 5–9).
        assert!(
            filled
                .iter()
                .all(|&(x, y)| (2..4).contains(&x) && (5..10).contains(&y))
        );
    }

    #[test]
    fn a_thin_rect_is_grown_to_show() {
        let mut c = Canvas::new([10, 10], (0.0, 10.0), (0.0, 10.0), Color32::TRANSPARENT);
        c.fill_rect([5.0, 5.0, 5.0, 5.0], Color32::RED, 2.0);
        assert_eq!(c.pixels.iter().filter(|&&p| p == Color32::RED).count(), 4);
    }

    #[test]
    fn a_line_joins_its_columns() {
        // A step from 1 to 8 between columns 4 and 5: column 5 reaches down to column 4's value.
        let cols = super::super::envelope::Columns {
            x0_s: 0.0,
            x1_s: 10.0,
            count: 10,
        };
        let env: Vec<Option<(f64, f64)>> = (0..10)
            .map(|k| Some(if k < 5 { (1.0, 1.0) } else { (8.0, 8.0) }))
            .collect();
        let mut c = Canvas::new([10, 10], (0.0, 10.0), (0.0, 10.0), Color32::TRANSPARENT);
        c.envelope_line(cols, &env, Color32::RED, 1.0);
        let column5: usize = (0..10)
            .filter(|r| c.pixels[r * 10 + 5] == Color32::RED)
            .count();
        assert!(column5 >= 7, "column 5 spans the step: {column5} pixels");
        let column2: usize = (0..10)
            .filter(|r| c.pixels[r * 10 + 2] == Color32::RED)
            .count();
        assert_eq!(column2, 1);
    }
}
