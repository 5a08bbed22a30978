//! Plot series drawn at the plot's resolution: each pixel column shows the range (min to max) of
//! the samples that fall in it, so a whole run of a million samples draws as a few thousand
//! rectangles in one mesh, and a spike narrower than a pixel still shows. A software rasteriser
//! pays per triangle; anti-aliased markers cost about a dozen each, a column's rectangle two.

use std::f64::consts::{PI, TAU};
use std::ops::RangeInclusive;

use egui::{Color32, Mesh, Pos2, Rect, Shape};
use egui_plot::{PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform};

/// How far the Δφ axis runs past 0 and 2π (radians): a phase difference near 0 is drawn in both
/// margins, so a trot's RH ≈ 0 reads as one band instead of jumping between bottom and top.
pub const PHASE_MARGIN_RAD: f64 = PI / 4.0;

/// The columns of a time axis `x0_s..x1_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Columns {
    /// Left edge, s.
    pub x0_s: f64,
    /// Right edge, s.
    pub x1_s: f64,
    /// Number of columns (about one per physical pixel).
    pub count: usize,
}

impl Columns {
    fn width_s(&self) -> f64 {
        (self.x1_s - self.x0_s) / self.count as f64
    }

    fn index(&self, t_s: f64) -> Option<usize> {
        let k = ((t_s - self.x0_s) / self.width_s()).floor();
        (k >= 0.0 && k < self.count as f64).then_some(k as usize)
    }

    /// Column `k`'s time span.
    pub fn span_s(&self, k: usize) -> (f64, f64) {
        let w = self.width_s();
        (self.x0_s + k as f64 * w, self.x0_s + (k + 1) as f64 * w)
    }
}

/// Each column's (min, max) of `v` over the samples whose time `t_s` falls in it.
pub fn envelope(t_s: &[f64], v: &[f64], cols: Columns) -> Vec<Option<(f64, f64)>> {
    let mut out = vec![None; cols.count];
    for (&t, &y) in t_s.iter().zip(v) {
        if let Some(k) = cols.index(t) {
            let e: &mut Option<(f64, f64)> = &mut out[k];
            *e = Some(e.map_or((y, y), |(lo, hi)| (lo.min(y), hi.max(y))));
        }
    }
    out
}

/// Each column's range of a phase in [0, 2π), taken the short way round: the range in [0, 2π)
/// or, where that is narrower, in [−π, π) (a phase hovering around 0 is then a narrow range
/// from just below 0 to just above, not 0 to 2π).
pub fn phase_envelope(t_s: &[f64], v: &[f64], cols: Columns) -> Vec<Option<(f64, f64)>> {
    let wrapped: Vec<f64> = v
        .iter()
        .map(|&y| if y >= PI { y - TAU } else { y })
        .collect();
    let straight = envelope(t_s, v, cols);
    let around_zero = envelope(t_s, &wrapped, cols);
    straight
        .into_iter()
        .zip(around_zero)
        .map(|(a, b)| match (a, b) {
            (Some(a), Some(b)) if b.1 - b.0 < a.1 - a.0 => Some(b),
            (a, _) => a,
        })
        .collect()
}

/// The rectangles (in plot units: time × value) that show a phase range on the Δφ axis
/// `−PHASE_MARGIN_RAD..=2π + PHASE_MARGIN_RAD`: the range itself and its copies one turn up and
/// down, each clipped to the axis.
pub fn phase_rects(x: (f64, f64), range: (f64, f64)) -> Vec<[f64; 4]> {
    let (lo_axis, hi_axis) = (-PHASE_MARGIN_RAD, TAU + PHASE_MARGIN_RAD);
    [-TAU, 0.0, TAU]
        .into_iter()
        .filter_map(|shift| {
            let (lo, hi) = (range.0 + shift, range.1 + shift);
            (hi >= lo_axis && lo <= hi_axis).then(|| [x.0, x.1, lo.max(lo_axis), hi.min(hi_axis)])
        })
        .collect()
}

/// Rectangles in plot units, `[x0, x1, y0, y1]`, drawn as one untextured mesh, each at least
/// `min_px` high and wide so a single sample shows.
pub struct Rects {
    base: PlotItemBase,
    rects: Vec<[f64; 4]>,
    colour: Color32,
    min_px: f32,
}

impl Rects {
    /// The rectangles `rects`, in `colour`, named `name` in the legend.
    pub fn new(name: impl Into<String>, rects: Vec<[f64; 4]>, colour: Color32) -> Self {
        Rects {
            base: PlotItemBase::new(name.into()),
            rects,
            colour,
            min_px: 1.5,
        }
    }

    /// The smallest size drawn, pixels.
    pub fn min_px(mut self, px: f32) -> Self {
        self.min_px = px;
        self
    }
}

impl PlotItem for Rects {
    fn shapes(&self, _ui: &egui::Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let mut mesh = Mesh::default();
        let half = self.min_px / 2.0;
        for r in &self.rects {
            let a = transform.position_from_point(&PlotPoint::new(r[0], r[2]));
            let b = transform.position_from_point(&PlotPoint::new(r[1], r[3]));
            let mut rect = Rect::from_two_pos(a, b);
            if rect.width() < self.min_px {
                rect = rect.expand2(egui::vec2(half - rect.width() / 2.0, 0.0));
            }
            if rect.height() < self.min_px {
                rect = rect.expand2(egui::vec2(0.0, half - rect.height() / 2.0));
            }
            mesh.add_colored_rect(rect, self.colour);
        }
        shapes.push(Shape::mesh(mesh));
    }

    fn initialize(&mut self, _x_range: RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        self.colour
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::None
    }

    fn bounds(&self) -> PlotBounds {
        let mut b = PlotBounds::NOTHING;
        for r in &self.rects {
            b.extend_with(&PlotPoint::new(r[0], r[2]));
            b.extend_with(&PlotPoint::new(r[1], r[3]));
        }
        b
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }
}

/// The points of a line through each column's min and max, in time order: a line plot of a
/// long series at one vertex pair per pixel column.
pub fn envelope_line(cols: Columns, env: &[Option<(f64, f64)>]) -> Vec<[f64; 2]> {
    let mut pts = Vec::with_capacity(env.len() * 2);
    for (k, e) in env.iter().enumerate() {
        if let Some((lo, hi)) = e {
            let (a, b) = cols.span_s(k);
            let mid = 0.5 * (a + b);
            pts.push([mid, *lo]);
            if hi > lo {
                pts.push([mid, *hi]);
            }
        }
    }
    pts
}

/// The pixel position of a plot point (for labels laid out in pixels).
pub fn px(transform: &PlotTransform, x: f64, y: f64) -> Pos2 {
    transform.position_from_point(&PlotPoint::new(x, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    const COLS: Columns = Columns {
        x0_s: 0.0,
        x1_s: 10.0,
        count: 10,
    };

    #[test]
    fn each_column_holds_the_range_of_its_samples() {
        let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
        let v: Vec<f64> = t.iter().map(|&t| t * 2.0).collect();
        let e = envelope(&t, &v, COLS);
        assert_eq!(e.len(), 10);
        let (lo, hi) = e[3].expect("samples in column 3");
        assert!(
            (lo - 6.0).abs() < 1e-9 && (hi - 7.8).abs() < 1e-9,
            "{lo} {hi}"
        );
    }

    #[test]
    fn a_spike_narrower_than_a_column_is_kept() {
        let t: Vec<f64> = (0..1000).map(|i| i as f64 * 0.01).collect();
        let mut v = vec![0.0; 1000];
        v[555] = 9.0;
        let e = envelope(&t, &v, COLS);
        assert_eq!(e[5], Some((0.0, 9.0)));
        assert_eq!(e[4], Some((0.0, 0.0)));
    }

    #[test]
    fn a_phase_around_zero_is_a_narrow_range_not_the_whole_turn() {
        let t = [0.1, 0.2, 0.3, 0.4];
        let v = [0.05, TAU - 0.05, 0.02, TAU - 0.1];
        let (lo, hi) = phase_envelope(&t, &v, COLS)[0].expect("column 0");
        assert!(
            (lo + 0.1).abs() < 1e-9 && (hi - 0.05).abs() < 1e-9,
            "{lo} {hi}"
        );
        // Drawn at the bottom and, one turn up, at the top: no jump across the plot.
        let rects = phase_rects((0.0, 1.0), (lo, hi));
        assert_eq!(rects.len(), 2, "{rects:?}");
        assert!(rects.iter().any(|r| r[2] < 0.0 && r[3] > 0.0));
        assert!(rects.iter().any(|r| r[2] < TAU && r[3] > TAU));
    }

    #[test]
    fn a_phase_at_pi_is_drawn_once() {
        let rects = phase_rects((0.0, 1.0), (PI - 0.1, PI + 0.1));
        assert_eq!(rects.len(), 1);
    }
}
