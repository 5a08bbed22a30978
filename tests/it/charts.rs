//! The PNG charts: decoded back and checked pixel by pixel where the chart says it drew.

use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};
use std::fmt::Write as _;
use std::path::Path;

use quadgait::analysis::Gait;
use quadgait::analysis::stance_intervals;
use quadgait::charts::{
    BACKGROUND_RGB, ChartError, EPISODE_SHADE_ALPHA, FIG12_SIZE, HEATMAP_SIZE_1D, HEATMAP_SIZE_2D,
    RUN_CHART_SIZE, fig12_chart, fig12_marker_px, heatmap_cell_px, heatmap_chart, run_chart,
};
use quadgait::controller::GaitParams;
use quadgait::model::Leg;
use quadgait::output::OutputError;
use quadgait::output::RUN_CSV_HEADER;
use quadgait::output::run_csv::{RunTrace, TimeMark, read_run_csv};
use quadgait::run::sweep::{GaitStats, SweepRow};
use quadgait::style::{LEG_RGB, NO_GAIT_RGB, gait_rgb};

/// A decoded RGB image.
struct Image {
    w: u32,
    h: u32,
    rgb: Vec<u8>,
}

impl Image {
    fn at(&self, x: i32, y: i32) -> [u8; 3] {
        assert!(
            x >= 0 && y >= 0 && (x as u32) < self.w && (y as u32) < self.h,
            "({x}, {y}) outside {}x{}",
            self.w,
            self.h
        );
        let i = 3 * (y as usize * self.w as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    fn distinct_colours(&self) -> usize {
        let mut seen: Vec<[u8; 3]> = self.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        seen.sort();
        seen.dedup();
        seen.len()
    }

    fn count(&self, pred: impl Fn([u8; 3]) -> bool) -> usize {
        self.rgb
            .chunks(3)
            .filter(|c| pred([c[0], c[1], c[2]]))
            .count()
    }
}

/// Decodes a chart; with `QUADGAIT_KEEP_CHARTS=DIR` set, also copies it there for a look.
fn decode(path: &Path) -> Image {
    if let (Some(dir), Some(name)) = (std::env::var_os("QUADGAIT_KEEP_CHARTS"), path.file_name()) {
        std::fs::copy(path, Path::new(&dir).join(name)).expect("chart kept");
    }
    let file = std::fs::File::open(path).expect("chart written");
    let mut reader = png::Decoder::new(file).read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected colour type {other:?}"),
    };
    let rgb = buf[..info.buffer_size()]
        .chunks(channels)
        .flat_map(|c| [c[0], c[1], c[2]])
        .collect();
    Image {
        w: info.width,
        h: info.height,
        rgb,
    }
}

fn close(a: [u8; 3], b: [u8; 3], tol: u8) -> bool {
    a.iter().zip(b).all(|(x, y)| x.abs_diff(y) <= tol)
}

/// A sweep row with the given maintained gaits (gait, cycles of its longest episode).
fn row(theta_deg: f64, params: &[(&str, f64)], gaits: &[(Gait, usize)], fell: bool) -> SweepRow {
    let episodes: BTreeMap<Gait, GaitStats> = gaits
        .iter()
        .map(|&(g, cycles)| {
            (
                g,
                GaitStats {
                    first_s: 10.0,
                    longest_s: 2.0 * cycles as f64,
                    longest_cycles: cycles,
                },
            )
        })
        .collect();
    SweepRow {
        theta_deg,
        params: params.iter().map(|(k, v)| ((*k).to_owned(), *v)).collect(),
        omega0_deg_s: theta_deg / 0.020,
        gaits: episodes.keys().copied().collect(),
        episodes,
        mean_speed_m_s: 0.02,
        fell,
        body_measured: true,
        lf_cycles: 100,
        cycle_fraction: [0.0; 6],
        premise: None,
    }
}

#[test]
fn fig12_markers_sit_on_their_gait_bands() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("fig12.png");
    // ω0 = 30, 40, 45, 60, 70 deg/s.
    let rows = vec![
        row(0.6, &[], &[(Gait::Walk, 12)], false),
        row(0.8, &[], &[(Gait::Trot, 8)], false),
        row(0.9, &[], &[], false),
        row(1.2, &[], &[], true),
        row(1.4, &[], &[(Gait::Walk, 7), (Gait::Trot, 9)], false),
    ];
    fig12_chart(&path, &rows, "gaits against ω0").expect("fig12 drawn");
    let img = decode(&path);
    assert_eq!((img.w, img.h), FIG12_SIZE);
    assert!(img.distinct_colours() > 10, "image is (nearly) uniform");

    // Bands top to bottom in Gait::ALL order (walk, trot first), "no gait" at the bottom; ω0
    // grows to the right; every band has its name printed (dark pixels) left of the plot.
    let mut last_y = 0;
    for g in Gait::ALL.map(Some).into_iter().chain([None]) {
        let (x, y) = fig12_marker_px(&rows, 30.0, g);
        assert!(
            y > last_y + 30,
            "{g:?} band at y = {y}, previous at {last_y}"
        );
        last_y = y;
        let label = (10..x - 20).any(|lx| (y - 4..=y + 4).any(|ly| img.at(lx, ly)[0] < 100));
        assert!(label, "no label for {g:?}");
    }
    assert!(last_y < FIG12_SIZE.1 as i32 - 40);
    let (x30, _) = fig12_marker_px(&rows, 30.0, None);
    let (x70, _) = fig12_marker_px(&rows, 70.0, None);
    assert!(x70 - x30 > 500, "30 and 70 deg/s at x = {x30}, {x70}");

    let px = |w: f64, g: Option<Gait>| {
        let (x, y) = fig12_marker_px(&rows, w, g);
        img.at(x, y)
    };
    let walk = gait_rgb(Some(Gait::Walk));
    let trot = gait_rgb(Some(Gait::Trot));
    // Maintained: a dot in the gait's colour; the other bands at that ω0 stay empty.
    assert_eq!(px(30.0, Some(Gait::Walk)), walk);
    assert_eq!(px(30.0, Some(Gait::Trot)), BACKGROUND_RGB);
    assert_eq!(px(30.0, Some(Gait::Pace)), BACKGROUND_RGB);
    assert_eq!(px(30.0, None), BACKGROUND_RGB);
    assert_eq!(px(40.0, Some(Gait::Trot)), trot);
    assert_eq!(px(40.0, Some(Gait::Walk)), BACKGROUND_RGB);
    assert_eq!(px(70.0, Some(Gait::Walk)), walk);
    assert_eq!(px(70.0, Some(Gait::Trot)), trot);
    // No gait: a grey tick on the bottom band, nothing on the gait bands.
    let tick = px(45.0, None);
    assert_ne!(tick, BACKGROUND_RGB);
    assert!(
        tick[0] == tick[1] && tick[1] == tick[2],
        "tick is grey: {tick:?}"
    );
    for g in Gait::ALL {
        assert_eq!(px(45.0, Some(g)), BACKGROUND_RGB, "{g:?} band at 45 deg/s");
    }
    // Fell: a red cross on the bottom band.
    let cross = px(60.0, None);
    assert!(
        cross[0] > 150 && cross[1] < 100 && cross[2] < 100,
        "fell cross is red: {cross:?}"
    );
    // The paper's conditions: hollow black rings (empty centre, dark rim) on walk and trot.
    for (w, g) in [
        (GaitParams::PAPER_WALK.omega0_deg_s(), Gait::Walk),
        (GaitParams::PAPER_TROT.omega0_deg_s(), Gait::Trot),
    ] {
        let (x, y) = fig12_marker_px(&rows, w, Some(g));
        assert_eq!(img.at(x, y), BACKGROUND_RGB, "ring centre at {w} is hollow");
        let rim = (x + 6..=x + 14).any(|xx| img.at(xx, y).iter().all(|&c| c < 80));
        assert!(rim, "no dark ring right of ({x}, {y}) for {g:?}");
        // ... and no ring on the other band.
        let other = if g == Gait::Walk {
            Gait::Trot
        } else {
            Gait::Walk
        };
        let (x, y) = fig12_marker_px(&rows, w, Some(other));
        let rim = (x + 6..=x + 14).any(|xx| img.at(xx, y).iter().all(|&c| c < 80));
        assert!(!rim, "unexpected ring at {w} on the {other:?} band");
    }
}

#[test]
fn fig12_with_no_rows_still_draws_the_paper_marks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("empty.png");
    fig12_chart(&path, &[], "no data").expect("drawn");
    let img = decode(&path);
    assert_eq!((img.w, img.h), FIG12_SIZE);
    assert!(img.distinct_colours() > 2);
}

/// `c` is `colour` over white at some opacity in [lo, hi] (within rounding).
fn is_tint(c: [u8; 3], colour: [u8; 3], lo: f64, hi: f64) -> bool {
    // Solve for the opacity on the channel where the colour differs most from white.
    let k = (0..3).max_by_key(|&i| 255 - colour[i]).unwrap_or(0);
    let a = (255.0 - c[k] as f64) / (255.0 - colour[k] as f64);
    if !(lo - 0.02..=hi + 0.02).contains(&a) {
        return false;
    }
    (0..3).all(|i| {
        let want = 255.0 * (1.0 - a) + colour[i] as f64 * a;
        (c[i] as f64 - want).abs() <= 3.0
    })
}

fn sample(img: &Image, rect: [i32; 4], fx: f64, fy: f64) -> [u8; 3] {
    let [l, t, r, b] = rect;
    let x = l + ((r - l) as f64 * fx).round() as i32;
    let y = t + ((b - t) as f64 * fy).round() as i32;
    img.at(x, y)
}

fn grid_rows() -> Vec<SweepRow> {
    vec![
        row(0.5, &[("sigma", 4.0)], &[(Gait::Walk, 20)], false),
        row(1.0, &[("sigma", 4.0)], &[(Gait::Trot, 6)], false),
        row(1.5, &[("sigma", 4.0)], &[], false),
        row(0.5, &[("sigma", 8.0)], &[], true),
        row(
            1.0,
            &[("sigma", 8.0)],
            &[(Gait::Pace, 10), (Gait::Trot, 7)],
            false,
        ),
        // (1.5, 8.0) was never run.
    ]
}

#[test]
fn heatmap_2d_cells_have_their_gait_colours() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("grid.png");
    let rows = grid_rows();
    heatmap_chart(&path, &rows, "theta_deg", Some("sigma"), "gait held").expect("drawn");
    let img = decode(&path);
    assert_eq!((img.w, img.h), HEATMAP_SIZE_2D);
    assert!(img.distinct_colours() > 10);
    let cell = |x: f64, y: f64| heatmap_cell_px(&rows, "theta_deg", Some("sigma"), x, Some(y));

    let walk = cell(0.5, 4.0).expect("walk cell");
    // θ' grows to the right, σ upwards, and neighbouring cells touch.
    let right = cell(1.0, 4.0).expect("cell");
    let above = cell(0.5, 8.0).expect("cell");
    assert!((right[0] - walk[2]).abs() <= 1, "{walk:?} {right:?}");
    assert!((walk[1] - above[3]).abs() <= 1, "{walk:?} {above:?}");
    assert!(
        walk[2] - walk[0] > 100 && walk[3] - walk[1] > 100,
        "{walk:?}"
    );
    // The longest episode of the sweep: the full gait colour.
    assert!(close(
        sample(&img, walk, 0.25, 0.25),
        gait_rgb(Some(Gait::Walk)),
        2
    ));
    // Six cycles: a pale trot tint.
    let trot = sample(&img, cell(1.0, 4.0).expect("trot cell"), 0.25, 0.25);
    assert!(
        is_tint(trot, gait_rgb(Some(Gait::Trot)), 0.3, 0.6),
        "{trot:?}"
    );
    // Two gaits maintained: the longer (pace, 10 cycles) is the one shown.
    let pace = sample(&img, cell(1.0, 8.0).expect("pace cell"), 0.25, 0.25);
    assert!(
        is_tint(pace, gait_rgb(Some(Gait::Pace)), 0.5, 0.95),
        "{pace:?}"
    );
    assert!(!is_tint(pace, gait_rgb(Some(Gait::Trot)), 0.0, 1.0));
    // No gait: grey.
    let none = cell(1.5, 4.0).expect("none cell");
    assert_eq!(sample(&img, none, 0.25, 0.25), NO_GAIT_RGB);
    // Fell (and no gait): grey inside, dark red along the edge.
    let fell = cell(0.5, 8.0).expect("fell cell");
    assert_eq!(sample(&img, fell, 0.25, 0.25), NO_GAIT_RGB);
    let edge = img.at(fell[0] + 1, (fell[1] + fell[3]) / 2);
    assert!(
        edge[0] > 90 && edge[1] < 30 && edge[2] < 30,
        "fell outline: {edge:?}"
    );
    // Not run: no cell, background where it would be.
    assert_eq!(cell(1.5, 8.0), None);
    let x = (none[0] + none[2]) / 2;
    let y = (fell[1] + fell[3]) / 2;
    assert_eq!(img.at(x, y), BACKGROUND_RGB);
}

#[test]
fn heatmap_1d_strip_stacks_rows_sharing_a_cell() {
    let dir = tempfile::tempdir().expect("tempdir");
    let rows = vec![
        row(0.5, &[], &[(Gait::Walk, 20)], false),
        row(1.0, &[], &[], false),
        row(1.5, &[], &[(Gait::Trot, 20)], false),
    ];
    let path = dir.path().join("strip.png");
    heatmap_chart(&path, &rows, "theta_deg", None, "strip").expect("drawn");
    let img = decode(&path);
    assert_eq!((img.w, img.h), HEATMAP_SIZE_1D);
    let cell = |x: f64| heatmap_cell_px(&rows, "theta_deg", None, x, None).expect("cell");
    assert!(close(
        sample(&img, cell(0.5), 0.25, 0.5),
        gait_rgb(Some(Gait::Walk)),
        2
    ));
    assert_eq!(sample(&img, cell(1.0), 0.25, 0.5), NO_GAIT_RGB);
    assert!(close(
        sample(&img, cell(1.5), 0.25, 0.5),
        gait_rgb(Some(Gait::Trot)),
        2
    ));
    assert_eq!(heatmap_cell_px(&rows, "theta_deg", None, 0.7, None), None);

    // The grid's rows on θ' alone: two per cell, stacked top (first) to bottom (second).
    let grid = grid_rows();
    let path = dir.path().join("stacked.png");
    heatmap_chart(&path, &grid, "theta_deg", None, "stacked").expect("drawn");
    let img = decode(&path);
    let rect = heatmap_cell_px(&grid, "theta_deg", None, 0.5, None).expect("cell");
    assert!(close(
        sample(&img, rect, 0.5, 0.2),
        gait_rgb(Some(Gait::Walk)),
        2
    ));
    assert_eq!(sample(&img, rect, 0.5, 0.8), NO_GAIT_RGB);
}

#[test]
fn heatmap_errors_name_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("bad.png");
    let rows = grid_rows();
    match heatmap_chart(&path, &rows, "theta_deg", Some("t1_ms"), "x") {
        Err(ChartError::Key { key, row, .. }) => assert_eq!((key.as_str(), row), ("t1_ms", 0)),
        other => panic!("expected a key error, got {other:?}"),
    }
    let e = heatmap_chart(&path, &[], "theta_deg", None, "x").expect_err("no rows");
    assert!(matches!(e, ChartError::NoData { .. }));
    assert!(e.to_string().contains("bad.png"), "{e}");
    assert!(!path.exists(), "nothing written on bad input");
}

#[test]
fn unwritable_path_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("no/such/dir/fig12.png");
    let rows = grid_rows();
    let e = fig12_chart(&path, &rows, "x").expect_err("unwritable");
    assert!(matches!(e, ChartError::Write { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("fig12.png") && !msg.contains('\n'), "{msg}");
    assert!(msg.contains("No such file"), "{msg}");
    let e = heatmap_chart(&path, &rows, "theta_deg", None, "x").expect_err("unwritable");
    assert!(matches!(e, ChartError::Write { .. }), "{e:?}");
    // A directory where the file should be: refused by its name (no .png), the input's fault.
    let e = fig12_chart(dir.path(), &rows, "x").expect_err("a directory");
    assert!(matches!(e, ChartError::NotPng { .. }), "{e:?}");
    let png_dir = dir.path().join("d.png");
    std::fs::create_dir(&png_dir).expect("dir");
    let e = fig12_chart(&png_dir, &rows, "x").expect_err("a directory");
    assert!(matches!(e, ChartError::Write { .. }), "{e:?}");
    // Not a PNG name.
    let e = fig12_chart(&dir.path().join("x.jpg"), &rows, "x").expect_err("not .png");
    assert!(matches!(e, ChartError::NotPng { .. }), "{e:?}");
    assert!(e.to_string().contains(".png") && e.is_input(), "{e}");
}

/// A run CSV of an ideal trot: 2 s cycles, LF with RH and RF with LH, 10 ms steps; stance (4 N)
/// in the second half of each leg's cycle.
fn trot_csv(duration_s: f64) -> String {
    let mut s = RUN_CSV_HEADER.join(",");
    s.push('\n');
    let steps = (duration_s / 0.01).round() as usize;
    for i in 0..steps {
        let t = i as f64 * 0.01;
        let lf = (1.5 * PI + TAU * t / 2.0).rem_euclid(TAU);
        let phases = [lf, (lf - PI).rem_euclid(TAU), (lf - PI).rem_euclid(TAU), lf];
        let dphi = [PI, PI, 0.0];
        let _ = write!(s, "{t:.2}");
        for p in phases {
            let _ = write!(s, ",{p:.6}");
        }
        for d in dphi {
            let _ = write!(s, ",{d:.6}");
        }
        for p in phases {
            let _ = write!(s, ",{:.4}", if p >= PI { 4.0 } else { 0.0 });
        }
        s.push_str(",trot\n");
    }
    s
}

#[test]
fn run_csv_of_a_trot_yields_a_maintained_trot() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    std::fs::write(&csv, trot_csv(30.0)).expect("csv");
    let trace = read_run_csv(&csv, 0.5).expect("read");
    assert_eq!(trace.t_s.len(), 3000);
    assert_eq!(trace.dphi.len(), 3000);
    assert_eq!(trace.stance.len(), 3000);
    // At t = 0 every leg is at mid-stance or mid-swing: LF and RH stand, LH and RF swing.
    assert_eq!(trace.stance[0], [true, false, false, true]);
    assert!((trace.dphi[0][0] - PI).abs() < 1e-5);
    // LF lifts off at t = 0.5, 2.5, ..., 28.5: 14 complete cycles, all trot.
    assert_eq!(trace.episodes.len(), 1, "{:?}", trace.episodes);
    let e = trace.episodes[0];
    assert_eq!(e.gait, Gait::Trot);
    assert_eq!(e.cycles, 14);
    assert!((e.start_s - 0.5).abs() < 0.02, "{e:?}");
    assert!((e.duration_s - 28.0).abs() < 0.03, "{e:?}");

    let png = dir.path().join("run.png");
    run_chart(&png, &trace, "ideal trot").expect("drawn");
    let img = decode(&png);
    assert_eq!((img.w, img.h), RUN_CHART_SIZE);
    assert!(img.distinct_colours() > 10);
    // The trot episode shades most of the top panel (about 1100 x 450 px).
    let c = gait_rgb(Some(Gait::Trot));
    let a = EPISODE_SHADE_ALPHA;
    let tint = c.map(|v| (255.0 * (1.0 - a) + v as f64 * a).round() as u8);
    let shaded = img.count(|p| close(p, tint, 3));
    assert!(shaded > 200_000, "only {shaded} trot-shaded pixels");
    // Footfall bars: dark pixels, about half of four rows (≈ 43 000; the lower panel shares its
    // height with the gait band).
    let dark = img.count(|p| p == [45, 45, 45]);
    assert!(dark > 35_000, "only {dark} stance pixels");
    // The gait band: every cycle of the ideal trot is a trot, in the trot colour.
    let band = img.count(|p| p == c);
    assert!(band > 10_000, "only {band} gait-band pixels");
    // Δφ in the legs' colours, the app's: RF's line at π (drawn over LH's) and RH's at 0.
    for leg in [Leg::RF, Leg::RH] {
        let n = img.count(|p| p == LEG_RGB[leg.index()]);
        assert!(n > 1000, "only {n} pixels in {leg:?}'s colour");
    }
}

#[test]
fn marks_are_dashed_lines_where_their_times_are() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    std::fs::write(&csv, trot_csv(30.0)).expect("csv");
    let plain = read_run_csv(&csv, 0.5).expect("read");
    let png = dir.path().join("plain.png");
    run_chart(&png, &plain, "marks").expect("drawn");
    let base = decode(&png);
    // The column where a mark at `t_s` draws its line: the column with the most pixels that
    // are near-black there and not in the unmarked chart.
    let column = |t_s: f64| -> (i32, usize) {
        let mut trace = plain.clone();
        trace.marks = vec![TimeMark {
            t_s,
            label: "theta' changed".into(),
        }];
        let png = dir.path().join(format!("mark{t_s}.png"));
        run_chart(&png, &trace, "marks").expect("drawn");
        let img = decode(&png);
        let dark = |c: [u8; 3]| c.iter().all(|&v| v < 60);
        (0..img.w as i32)
            .map(|x| {
                let n = (0..RUN_CHART_SIZE.1 as i32 / 2)
                    .filter(|&y| dark(img.at(x, y)) && !dark(base.at(x, y)))
                    .count();
                (x, n)
            })
            .max_by_key(|&(_, n)| n)
            .expect("columns")
    };
    let (x1, n1) = column(7.5);
    let (x2, n2) = column(15.0);
    let (x3, n3) = column(22.5);
    // Dashed (6 on, 4 off) over the ~440 px tall panel: about 260 px in its column.
    for n in [n1, n2, n3] {
        assert!(
            (150..=450).contains(&n),
            "{n} new dark pixels in the mark's column"
        );
    }
    // Equal steps in time are equal steps on the axis (within 2 px of rounding).
    assert!(x1 < x2 && x2 < x3, "{x1} {x2} {x3}");
    assert!(((x3 - x2) - (x2 - x1)).abs() <= 2, "{x1} {x2} {x3}");
    // A mark outside the window is not drawn.
    let mut outside = plain.clone();
    outside.marks = vec![TimeMark {
        t_s: 99.0,
        label: "later".into(),
    }];
    let png = dir.path().join("outside.png");
    run_chart(&png, &outside, "marks").expect("drawn");
    assert!(
        decode(&png).rgb == base.rgb,
        "a mark outside the run was drawn"
    );
}

#[test]
fn run_csv_problems() {
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("run.csv");
    // Rows reach the file whole: a cut last line is damage, an error naming its line.
    let whole = trot_csv(1.0);
    std::fs::write(&csv, &whole).expect("csv");
    let trace = read_run_csv(&csv, 0.5).expect("read");
    assert_eq!(trace.t_s.len(), 100);
    assert!(trace.episodes.is_empty());
    let mut text = whole.clone();
    text.push_str("1.00,0.1,0.2");
    std::fs::write(&csv, &text).expect("csv");
    let msg = read_run_csv(&csv, 0.5).expect_err("cut").to_string();
    assert!(msg.contains("line 102"), "{msg}");
    // Time going back, a phase that is not an angle, a line that is not UTF-8: each an error.
    let rows: Vec<&str> = whole.lines().collect();
    let back = rows[..=3]
        .iter()
        .chain(&rows[2..=2])
        .copied()
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&csv, back + "\n").expect("csv");
    let msg = read_run_csv(&csv, 0.5).expect_err("back").to_string();
    assert!(
        msg.contains("line 5") && msg.contains("back in time"),
        "{msg}"
    );
    let mut cells: Vec<&str> = rows[1].split(',').collect();
    cells[1] = "99";
    std::fs::write(&csv, format!("{}\n{}\n", rows[0], cells.join(","))).expect("csv");
    let msg = read_run_csv(&csv, 0.5).expect_err("angle").to_string();
    assert!(
        msg.contains("line 2") && msg.contains("phase_lf 99"),
        "{msg}"
    );
    let mut bytes = whole.clone().into_bytes();
    bytes.extend_from_slice(b"1.00,\xff\xfe,0\n");
    std::fs::write(&csv, bytes).expect("csv");
    let msg = read_run_csv(&csv, 0.5).expect_err("utf-8").to_string();
    assert!(msg.contains("line 102"), "{msg}");
    // A corrupt line in the middle is an error naming the file and the line.
    let mut lines: Vec<&str> = whole.lines().collect();
    lines[5] = "0.04,x,1,1,1,1,1,1,1,1,1,1,none";
    std::fs::write(&csv, lines.join("\n")).expect("csv");
    let e = read_run_csv(&csv, 0.5).expect_err("corrupt");
    let msg = e.to_string();
    assert!(
        msg.contains("run.csv") && msg.contains("line 6") && msg.contains("phase_lf"),
        "{msg}"
    );
    // Not a run CSV.
    std::fs::write(&csv, "a,b\n1,2\n").expect("csv");
    assert!(matches!(
        read_run_csv(&csv, 0.5),
        Err(OutputError::Read { .. })
    ));
    // Missing.
    assert!(matches!(
        read_run_csv(&dir.path().join("missing.csv"), 0.5),
        Err(OutputError::Read { .. })
    ));
    // Nothing to draw.
    let e = run_chart(&dir.path().join("x.png"), &RunTrace::default(), "x").expect_err("empty");
    assert!(matches!(e, ChartError::NoData { .. }));
}

#[test]
fn a_5000_s_run_renders_in_seconds() {
    // 500 000 steps of an irregular gait: many stance flickers, phase differences drifting.
    let n = 500_000;
    let mut trace = RunTrace::default();
    for i in 0..n {
        let t = i as f64 * 0.01;
        trace.t_s.push(t);
        trace.dphi.push([
            (t * 0.01).rem_euclid(TAU),
            (PI + t * 0.003).rem_euclid(TAU),
            (t * 0.007).rem_euclid(TAU),
        ]);
        let phase = (t * 0.7).rem_euclid(1.0);
        trace
            .stance
            .push([phase > 0.4, phase < 0.6, (i % 3) != 0, phase > 0.1]);
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let png = dir.path().join("long.png");
    let start = std::time::Instant::now();
    run_chart(&png, &trace, "5000 s").expect("drawn");
    let secs = start.elapsed().as_secs_f64();
    eprintln!("5000 s run drawn in {secs:.2} s");
    assert!(secs < 20.0, "took {secs:.1} s");
    let img = decode(&png);
    assert_eq!((img.w, img.h), RUN_CHART_SIZE);
}

#[test]
fn dense_theta_sweep_keeps_markers_apart() {
    // Fig. 12's sweep: θ' = 0.20 .. 1.70 by 0.01 (ω0 = 10 .. 85 deg/s), walk below 1.0°, trot
    // above, none in every tenth condition.
    let rows: Vec<SweepRow> = (0..=150)
        .map(|i| {
            let theta = ((0.20 + i as f64 * 0.01) * 1e9).round() / 1e9;
            let gait = if theta < 1.0 { Gait::Walk } else { Gait::Trot };
            let gaits: &[(Gait, usize)] = if i % 10 == 0 { &[] } else { &[(gait, 8)] };
            row(theta, &[], gaits, i % 25 == 0)
        })
        .collect();
    let dir = tempfile::tempdir().expect("tempdir");
    let fig12 = dir.path().join("dense_fig12.png");
    fig12_chart(&fig12, &rows, "dense").expect("drawn");
    let img = decode(&fig12);
    let walk = gait_rgb(Some(Gait::Walk));
    let trot = gait_rgb(Some(Gait::Trot));
    for r in &rows {
        let (x, y) = fig12_marker_px(&rows, r.omega0_deg_s, Some(Gait::Walk));
        let (xt, yt) = fig12_marker_px(&rows, r.omega0_deg_s, Some(Gait::Trot));
        match r.gaits.first() {
            Some(Gait::Walk) => assert_eq!(img.at(x, y), walk, "walk at {}", r.omega0_deg_s),
            Some(Gait::Trot) => assert_eq!(img.at(xt, yt), trot, "trot at {}", r.omega0_deg_s),
            _ => {
                let (xn, yn) = fig12_marker_px(&rows, r.omega0_deg_s, None);
                assert_ne!(img.at(xn, yn), BACKGROUND_RGB, "tick at {}", r.omega0_deg_s);
            }
        }
    }
    // Neighbouring conditions stay distinguishable: between two walk dots there is background.
    let (x0, y) = fig12_marker_px(&rows, 11.0, Some(Gait::Walk));
    let (x1, _) = fig12_marker_px(&rows, 11.5, Some(Gait::Walk));
    assert!(x1 - x0 >= 4, "conditions {} px apart", x1 - x0);
    assert!((x0..=x1).any(|x| img.at(x, y) == BACKGROUND_RGB));

    let strip = dir.path().join("dense_strip.png");
    heatmap_chart(&strip, &rows, "theta_deg", None, "dense strip").expect("drawn");
    let img = decode(&strip);
    for r in &rows {
        let rect = heatmap_cell_px(&rows, "theta_deg", None, r.theta_deg, None).expect("cell");
        let want = match r.gaits.first() {
            Some(&g) => gait_rgb(Some(g)),
            None => NO_GAIT_RGB,
        };
        assert!(
            close(sample(&img, rect, 0.5, 0.25), want, 2),
            "cell at {}",
            r.theta_deg
        );
    }
}

#[test]
fn run_csv_round_trip_finds_the_simulations_own_episodes() {
    use quadgait::controller::GaitParams;
    use quadgait::model::Robot;
    use quadgait::output::RunCsvWriter;
    use quadgait::run::experiment::run_condition;
    use std::sync::atomic::AtomicBool;

    // θ' = 1.50° for 120 s, a few seconds of wall time: the default robot maintains a trot from
    // about 6 s. What the CSV gives back must be what the run itself found.
    let robot = Robot::load_default().expect("default robot");
    let dir = tempfile::tempdir().expect("tempdir");
    let csv = dir.path().join("trot.csv");
    let mut writer =
        RunCsvWriter::create(&csv, quadgait::analysis::DEFAULT_TOLERANCE_RAD).expect("csv");
    let result = run_condition(
        &robot,
        GaitParams {
            theta_deg: 1.50,
            ..GaitParams::PAPER_WALK
        },
        120.0,
        &AtomicBool::new(false),
        |s| writer.write(s),
    )
    .expect("ran");
    writer.flush().expect("flushed");
    drop(writer);
    let threshold = robot.config.controller.contact_threshold_n;
    let trace = read_run_csv(&csv, threshold).expect("read");
    assert_eq!(trace.t_s.len() as u64, result.steps);
    let want = result.analyzer.maintained();
    assert!(!want.is_empty(), "the run maintained no gait");
    assert_eq!(
        trace.episodes.len(),
        want.len(),
        "{:?} vs {want:?}",
        trace.episodes
    );
    for (got, want) in trace.episodes.iter().zip(&want) {
        assert_eq!((got.gait, got.cycles), (want.gait, want.cycles));
        assert!(
            (got.start_s - want.start_s).abs() < 0.011,
            "{got:?} vs {want:?}"
        );
    }
    // Stance as the analyzer counts it: the same contact duty factor per leg.
    let duty = result.analyzer.contact_duty();
    for leg in 0..4 {
        let stance = trace.stance.iter().filter(|s| s[leg]).count() as f64;
        let got = stance / trace.stance.len() as f64;
        assert!(
            (got - duty[leg]).abs() < 0.01,
            "leg {leg}: {got} vs {}",
            duty[leg]
        );
    }
    let png = dir.path().join("trot.png");
    run_chart(&png, &trace, "paper trot condition, 120 s").expect("drawn");
    assert_eq!(
        (decode(&png).w, decode(&png).h),
        RUN_CHART_SIZE,
        "run chart size"
    );
}

#[test]
fn stance_intervals_are_the_runs_of_contact_merged_across_short_gaps() {
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let s = [true, true, false, true, false, true];
    assert_eq!(
        stance_intervals(&t, s, 0.0),
        vec![(0.0, 2.0), (3.0, 4.0), (5.0, 5.0)]
    );
    assert_eq!(
        stance_intervals(&t, s, 1.5),
        vec![(0.0, 5.0)],
        "gaps of 1 s merge below 1.5 s"
    );
}
