//! Heat maps of the gait a sweep maintained over one swept key (a strip) or two (a map).

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::run::sweep::SweepRow;

/// Size of [`heatmap_chart`]'s image with two keys, pixels.
pub const HEATMAP_SIZE_2D: (u32, u32) = (1200, 700);

/// Size of [`heatmap_chart`]'s image with one key (a single strip), pixels.
pub const HEATMAP_SIZE_1D: (u32, u32) = (1200, 320);

const HEATMAP_LAYOUT_2D: Layout = Layout {
    size: HEATMAP_SIZE_2D,
    title_h: 40,
    legend_w: 260,
    margin: [10, 0, 14, 20],
    label_left: 90,
    label_bottom: 60,
};

const HEATMAP_LAYOUT_1D: Layout = Layout {
    size: HEATMAP_SIZE_1D,
    title_h: 40,
    legend_w: 260,
    margin: [10, 0, 14, 20],
    label_left: 30,
    label_bottom: 60,
};

/// A row's value of a swept key: `theta_deg`, or the named entry of `params`.
fn key_value(row: &SweepRow, key: &str) -> Option<f64> {
    if key == "theta_deg" {
        Some(row.theta_deg)
    } else {
        row.params.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    }
}

/// The distinct values of one heat-map axis and the cell edges around them (midpoints between
/// neighbours, half a gap beyond the ends).
#[derive(Clone, Debug)]
struct CellAxis {
    values: Vec<f64>,
    edges: Vec<f64>,
}

impl CellAxis {
    fn new(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| same_value(*a, *b));
        let edges = match values.as_slice() {
            [] => vec![0.0, 1.0],
            [v] => {
                let h = (v.abs() * 0.05).max(0.5);
                vec![v - h, v + h]
            }
            vs => {
                let n = vs.len();
                let mut e = Vec::with_capacity(n + 1);
                e.push(vs[0] - (vs[1] - vs[0]) / 2.0);
                e.extend(vs.windows(2).map(|w| (w[0] + w[1]) / 2.0));
                e.push(vs[n - 1] + (vs[n - 1] - vs[n - 2]) / 2.0);
                e
            }
        };
        CellAxis { values, edges }
    }

    fn index(&self, v: f64) -> Option<usize> {
        self.values.iter().position(|&a| same_value(a, v))
    }

    fn range(&self) -> Range<f64> {
        let lo = self.edges.first().copied().unwrap_or(0.0);
        let hi = self.edges.last().copied().unwrap_or(1.0);
        lo..hi
    }
}

/// Axis ticks: at the swept values themselves when there are at most `max` of them, else at the
/// multiples of a round step (1, 2 or 5 × 10^k) within the values' span.
fn ticks(values: &[f64], max: usize) -> Vec<f64> {
    let max = max.max(2);
    let (Some(&lo), Some(&hi)) = (values.first(), values.last()) else {
        return Vec::new();
    };
    if values.len() <= max || hi <= lo {
        return values.to_vec();
    }
    let raw = (hi - lo) / (max - 1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A swept value as a tick label: at most six decimals, trailing zeros dropped.
fn tick_label(v: &f64) -> String {
    let mut s = format!("{v:.6}");
    while s.contains('.') && (s.ends_with('0') || s.ends_with('.')) {
        s.pop();
    }
    if s == "-0" { "0".into() } else { s }
}

fn same_value(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// A heat map's geometry: its layout, axes, frame and the rows of each cell.
struct Heatmap {
    layout: Layout,
    x: CellAxis,
    y: Option<CellAxis>,
    frame: PlotArea,
    /// (x index, y index, row indices in input order).
    cells: Vec<(usize, usize, Vec<usize>)>,
}

impl Heatmap {
    fn new(
        path: &Path,
        rows: &[SweepRow],
        x_key: &str,
        y_key: Option<&str>,
    ) -> Result<Self, ChartError> {
        if rows.is_empty() {
            return Err(ChartError::NoData {
                path: path.to_owned(),
                why: "the sweep has no rows".into(),
            });
        }
        let value = |i: usize, row: &SweepRow, key: &str| {
            key_value(row, key).ok_or_else(|| ChartError::Key {
                path: path.to_owned(),
                key: key.to_owned(),
                row: i,
            })
        };
        let mut xy: Vec<(f64, Option<f64>)> = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let x = value(i, row, x_key)?;
            let y = y_key.map(|k| value(i, row, k)).transpose()?;
            xy.push((x, y));
        }
        let x = CellAxis::new(xy.iter().map(|p| p.0).collect());
        let y = y_key.map(|_| CellAxis::new(xy.iter().filter_map(|p| p.1).collect()));
        let layout = if y.is_some() {
            HEATMAP_LAYOUT_2D
        } else {
            HEATMAP_LAYOUT_1D
        };
        let y_range = y.as_ref().map_or(0.0..1.0, CellAxis::range);
        let frame = layout.frame(layout.title_h..layout.size.1, x.range(), y_range);
        let mut cells: Vec<(usize, usize, Vec<usize>)> = Vec::new();
        for (i, (xv, yv)) in xy.iter().enumerate() {
            let xi = x.index(*xv).unwrap_or(0);
            let yi = match (&y, yv) {
                (Some(axis), Some(v)) => axis.index(*v).unwrap_or(0),
                _ => 0,
            };
            match cells.iter_mut().find(|c| c.0 == xi && c.1 == yi) {
                Some(c) => c.2.push(i),
                None => cells.push((xi, yi, vec![i])),
            }
        }
        Ok(Heatmap {
            layout,
            x,
            y,
            frame,
            cells,
        })
    }

    /// Data rectangle of cell (xi, yi): x edges and y edges.
    fn cell(&self, xi: usize, yi: usize) -> (f64, f64, f64, f64) {
        let (y0, y1) = match &self.y {
            Some(a) => (a.edges[yi], a.edges[yi + 1]),
            None => (0.0, 1.0),
        };
        (self.x.edges[xi], self.x.edges[xi + 1], y0, y1)
    }

    /// Pixel rectangle [left, top, right, bottom] of a data rectangle.
    fn px_rect(&self, (x0, x1, y0, y1): (f64, f64, f64, f64)) -> [i32; 4] {
        let (l, b) = self.frame.px(x0, y0);
        let (r, t) = self.frame.px(x1, y1);
        [l, t, r, b]
    }
}

/// Fill of one heat-map cell: the gait's colour over white, opaque for the sweep's longest
/// episode and paler for shorter ones (35 % at the six-cycle minimum), grey for no gait.
fn cell_colour(dominant: Option<(Gait, usize)>, max_cycles: usize) -> RGBColor {
    match dominant {
        None => rgb(NO_GAIT_RGB),
        Some((g, cycles)) => {
            let lo = quadgait_core::analysis::MAINTAINED_MIN_CYCLES as f64;
            let hi = (max_cycles as f64).max(lo);
            let t = if hi > lo {
                ((cycles as f64).max(lo) / lo).ln() / (hi / lo).ln()
            } else {
                1.0
            };
            let a = 0.35 + 0.65 * t.clamp(0.0, 1.0);
            let c = gait_rgb(Some(g));
            let mix = |i: usize| (255.0 * (1.0 - a) + c[i] as f64 * a).round() as u8;
            RGBColor(mix(0), mix(1), mix(2))
        }
    }
}

/// The pixel rectangle `[left, top, right, bottom]` (inclusive) of the cell that [`heatmap_chart`]
/// draws for the condition at `x_value` (and `y_value` on a two-key map), for the same arguments;
/// `None` when no row has those values or a key is missing. When several rows share a cell,
/// [`heatmap_chart`] stacks them as horizontal stripes of this rectangle, in input order.
pub fn heatmap_cell_px(
    rows: &[SweepRow],
    x_key: &str,
    y_key: Option<&str>,
    x_value: f64,
    y_value: Option<f64>,
) -> Option<[i32; 4]> {
    let map = Heatmap::new(Path::new(""), rows, x_key, y_key).ok()?;
    let xi = map.x.index(x_value)?;
    let yi = match (&map.y, y_value) {
        (Some(axis), Some(v)) => axis.index(v)?,
        (None, None) => 0,
        _ => return None,
    };
    map.cells
        .iter()
        .find(|c| c.0 == xi && c.1 == yi)
        .map(|_| map.px_rect(map.cell(xi, yi)))
}

/// Draws the gait held by each condition of a sweep as a grid over one swept key (`y_key` None:
/// a single strip) or two: a key's value is the row's `theta_deg` for "theta_deg", else its entry
/// in `params`. Each cell is filled with the fixed colour ([`gait_rgb`]) of the gait of the row's
/// longest maintained episode ([`SweepRow::dominant`]), paler the fewer LF cycles that episode
/// held, with the cycle count printed where the cell is large enough; grey where no gait was
/// maintained, outlined in dark red where the robot fell; white where no condition was run.
/// A PNG of 1200×700 (two keys) or 1200×320 (one key), axis labels being the key names. The
/// paper's Fig. 12 is the one-key case over θ'.
pub fn heatmap_chart(
    path: &Path,
    rows: &[SweepRow],
    x_key: &str,
    y_key: Option<&str>,
    title: &str,
) -> Result<(), ChartError> {
    let map = Heatmap::new(path, rows, x_key, y_key)?;
    let l = map.layout;
    let max_cycles = rows
        .iter()
        .filter_map(|r| r.dominant().map(|d| d.1.longest_cycles))
        .max()
        .unwrap_or(0);
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (chart_area, legend_area) = body.split_horizontally(l.size.0 - l.legend_w);
        let mut chart = l.chart(&chart_area, map.frame.x.clone(), map.frame.y.clone())?;
        let mut mesh = chart.configure_mesh();
        // Ticks at the swept values themselves, drawn below; plotters' own labels are off.
        mesh.disable_x_mesh()
            .disable_y_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc(x_key)
            .label_style(font(14))
            .axis_desc_style(font(15));
        if let Some(k) = y_key {
            mesh.y_desc(k);
        }
        mesh.draw()?;
        draw_ticks(root, &map)?;
        draw_cells(root, &mut chart, &map, rows, max_cycles)?;
        heatmap_legend(&legend_area, max_cycles)
    })
}

/// Ticks and labels at the swept values themselves, on both axes.
fn draw_ticks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &Heatmap,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let f = &map.frame;
    let tick = font(14);
    for v in ticks(&map.x.values, 12) {
        let (x, _) = f.px(v, f.y.start);
        root.draw(&PathElement::new(
            vec![(x, f.bottom), (x, f.bottom + 5)],
            BLACK.stroke_width(1),
        ))?;
        root.draw(&Text::new(
            tick_label(&v),
            (x, f.bottom + 8),
            tick.pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
    }
    if let Some(axis) = &map.y {
        for v in ticks(&axis.values, 16) {
            let (_, y) = f.px(f.x.start, v);
            root.draw(&PathElement::new(
                vec![(f.left - 6, y), (f.left - 1, y)],
                BLACK.stroke_width(1),
            ))?;
            root.draw(&Text::new(
                tick_label(&v),
                (f.left - 9, y),
                tick.pos(Pos::new(HPos::Right, VPos::Center)),
            ))?;
        }
    }
    Ok(())
}

/// Each cell filled (a stripe per condition in it, from the top down in input order), then the
/// outlines of the cells where the robot fell, then the cycle counts where they fit.
fn draw_cells<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    map: &Heatmap,
    rows: &[SweepRow],
    max_cycles: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut fell_rects: Vec<[i32; 4]> = Vec::new();
    let mut numbers: Vec<([i32; 4], usize, RGBColor)> = Vec::new();
    for (xi, yi, members) in &map.cells {
        let (x0, x1, y0, y1) = map.cell(*xi, *yi);
        let n = members.len() as f64;
        for (k, &ri) in members.iter().enumerate() {
            let row = &rows[ri];
            let dom = row.dominant().map(|(g, s)| (g, s.longest_cycles));
            let colour = cell_colour(dom, max_cycles);
            let s1 = y1 - (y1 - y0) * k as f64 / n;
            let s0 = y1 - (y1 - y0) * (k + 1) as f64 / n;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x0, s0), (x1, s1)],
                colour.filled(),
            )))?;
            let rect = map.px_rect((x0, x1, s0, s1));
            if row.fell {
                fell_rects.push(rect);
            }
            if let Some((_, cycles)) = dom {
                let luma =
                    0.299 * colour.0 as f64 + 0.587 * colour.1 as f64 + 0.114 * colour.2 as f64;
                let ink = if luma < 110.0 { WHITE } else { BLACK };
                numbers.push((rect, cycles, ink));
            }
        }
    }
    for [left, top, right, bottom] in fell_rects {
        // Up to 3 px, thinner on narrow cells so that the fill still shows.
        let width = ((right - left).min(bottom - top) / 6).clamp(1, 3);
        for k in 0..width {
            root.draw(&Rectangle::new(
                [(left + k, top + k), (right - k, bottom - k)],
                FELL_OUTLINE.stroke_width(1),
            ))?;
        }
    }
    for ([left, top, right, bottom], cycles, ink) in numbers {
        let text = cycles.to_string();
        if right - left >= 9 * text.len() as i32 + 8 && bottom - top >= 18 {
            root.draw(&Text::new(
                text,
                ((left + right) / 2, (top + bottom) / 2),
                font(12)
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))?;
        }
    }
    Ok(())
}

/// The legend: each gait, no gait, fell, and what paler means.
fn heatmap_legend<DB: DrawingBackend>(
    legend_area: &DrawingArea<DB, Shift>,
    max_cycles: usize,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut entries: Vec<(Swatch, String)> = Gait::ALL
        .iter()
        .map(|&g| (Swatch::Block(rgb(gait_rgb(Some(g)))), label(g)))
        .collect();
    entries.push((Swatch::Block(rgb(NO_GAIT_RGB)), "no gait maintained".into()));
    entries.push((Swatch::Outline(FELL_OUTLINE), "fell".into()));
    let y = draw_legend(legend_area, 20, "gait of the longest episode", &entries)?;
    let note = format!("paler: fewer LF cycles (6 .. {})", max_cycles.max(6));
    legend_area.draw(&Text::new(
        note,
        (10, y + 6),
        font(12).pos(Pos::new(HPos::Left, VPos::Center)),
    ))?;
    Ok(())
}
