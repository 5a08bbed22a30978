//! The real window under Xvfb on the software adapter: what it draws, what it records, and the one
//! line it prints where there is no display.

use crate::common::assert_clean_failure;
use std::path::Path;
use std::process::Command as Process;

use quadgait::render::offscreen::Image;

/// Fails in one line naming what the window test needs when it is missing: `xvfb-run`, or a
/// Vulkan driver (lavapipe on a machine without a GPU).
fn require_window_prerequisites() {
    let has = |tool: &str| {
        std::env::var_os("PATH")
            .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file()))
    };
    assert!(
        has("xvfb-run"),
        "the window test needs xvfb-run on PATH: apt-get install xvfb xauth (.ci/run does)"
    );
}

fn app_screenshot(dir: &Path, name: &str, frames: u32) -> Image {
    require_window_prerequisites();
    let shot = dir.join(name);
    let o = Process::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_quadgait"))
        .args(["--speed", "max", "--size", "1024x640"])
        .args(["--exit-after-frames", &frames.to_string(), "--screenshot"])
        .arg(&shot)
        .output()
        .expect("xvfb-run is installed (apt-get install xvfb; .ci/run does)");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "{}the app under Xvfb: {}\n{err}",
        if err.contains("adapter") {
            "no Vulkan driver (apt-get install mesa-vulkan-drivers for lavapipe); "
        } else {
            ""
        },
        o.status,
    );
    Image::load_png(&shot).expect("the screenshot is a PNG")
}

/// Pixels in `region` (x0, y0, x1, y1) satisfying `pred`, as a fraction.
fn fraction(img: &Image, region: [u32; 4], pred: impl Fn([u8; 4]) -> bool) -> f64 {
    let [x0, y0, x1, y1] = region;
    let mut n = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            n += usize::from(pred(img.pixel(x, y)));
        }
    }
    n as f64 / ((x1 - x0) * (y1 - y0)) as f64
}

#[test]
fn the_window_shows_the_3d_view_and_live_plots_under_xvfb() {
    let dir = tempfile::tempdir().expect("tempdir");
    let early = app_screenshot(dir.path(), "early.png", 60);
    let late = app_screenshot(dir.path(), "late.png", 300);
    assert_eq!((late.width, late.height), (1024, 640));
    // The window is 1024×640: status bar on top, controls (300 px) on the right, plots along
    // the bottom (330 px), the 3D view in the middle. Regions well inside each.
    let view = [40, 60, 680, 280];
    let plots = [60, 360, 680, 620];
    let panel = late.pixel(1010, 630);
    let not_panel = |p: [u8; 4]| (0..3).any(|i| p[i].abs_diff(panel[i]) > 12);
    let sat = |p: [u8; 4]| {
        let max = p[0].max(p[1]).max(p[2]) as f32;
        let min = p[0].min(p[1]).min(p[2]) as f32;
        max > 40.0 && (max - min) / max > 0.35
    };
    let v = fraction(&late, view, not_panel);
    assert!(
        v > 0.9,
        "the 3D view is drawn (sky, floor, robot): {v:.3} of it differs from the panels"
    );
    let robot = fraction(&late, view, sat);
    assert!(robot > 0.005, "the robot is in the view: {robot:.4}");
    let dots = fraction(&late, plots, sat);
    assert!(dots > 0.003, "the plots have data drawn: {dots:.4}");
    // Different sim times: the plots differ.
    let [x0, y0, x1, y1] = plots;
    let mut changed = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            let (a, b) = (early.pixel(x, y), late.pixel(x, y));
            changed += usize::from((0..3).any(|i| a[i].abs_diff(b[i]) > 24));
        }
    }
    assert!(
        changed > 500,
        "the plots changed between the two screenshots: {changed} pixels"
    );
}

#[test]
fn without_a_display_the_app_says_what_to_do_instead() {
    let o = Process::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["--exit-after-frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("runs");
    assert_clean_failure(&o, 1, "quadgait capture");
    assert_clean_failure(&o, 1, "xvfb-run");
}

#[test]
fn record_writes_the_window_to_a_gif_and_refuses_other_extensions() {
    require_window_prerequisites();
    let dir = tempfile::tempdir().expect("tempdir");
    let clip = dir.path().join("window.gif");
    let o = Process::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 800x600x24"])
        .arg(env!("CARGO_BIN_EXE_quadgait"))
        .args(["--size", "640x400", "--exit-after-frames", "40", "--record"])
        .arg(&clip)
        .output()
        .expect("xvfb-run is installed (apt-get install xvfb; .ci/run does)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (canvas, frames) = crate::common::gif_frame_sizes(&clip);
    assert_eq!(canvas, (640, 400));
    let frames = frames.len();
    assert!(frames >= 2, "the clip holds {frames} frames");
    let bad = dir.path().join("window.txt");
    let o = Process::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["--exit-after-frames", "1", "--record"])
        .arg(&bad)
        .output()
        .expect("runs");
    assert_clean_failure(&o, 2, ".gif or .mp4");
    assert!(!bad.exists(), "nothing was written for the refused clip");
}
