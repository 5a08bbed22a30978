//! The web build in a real browser (docs/app.md, "In a browser"): builds the page with
//! `tools/build_web.sh` (in its own target folder), then `tools/web_check.py` serves it, opens it
//! in headless Chromium (software WebGL2), waits for the simulation to advance, reads the state
//! through the page's exported function, sets θ′ through the page and checks the legs' step rate
//! follows, and saves a screenshot, whose pixels this test checks: not blank, and the robot's own
//! colours (the teal body and the purple weight, which neither the panels nor the plots use) in
//! the 3D view, and the floor in the same shades as a native capture's.
//!
//! Needs the wasm32 target, wasm-bindgen-cli at the lock's version, python3 with selenium, and
//! Debian's chromium and chromium-driver (`.ci/run` installs them); without any of them it fails
//! saying which is missing, never passes unchecked.

use std::path::{Path, PathBuf};
use std::process::Command;

use quadgait::model::PartKind;
use quadgait::render::part_colour;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn python() -> String {
    std::env::var("QUADGAIT_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// Runs `cmd`, failing the test with its output if it does not succeed; its stdout.
fn run(what: &str, cmd: &mut Command) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{stderr}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The number after `"key":` in the script's one-line JSON summary.
fn number(summary: &str, key: &str) -> f64 {
    let pat = format!("\"{key}\": ");
    let at = summary
        .find(&pat)
        .unwrap_or_else(|| panic!("no {key} in {summary}"));
    let rest = &summary[at + pat.len()..];
    rest[..rest.find([',', '}']).unwrap_or(rest.len())]
        .trim()
        .parse()
        .unwrap_or_else(|e| panic!("{key} in {summary}: {e}"))
}

/// Hue in degrees and saturation of an 8-bit sRGB pixel.
fn hue_saturation(p: &[u8]) -> (f32, f32) {
    let [r, g, b] = [p[0], p[1], p[2]].map(|c| f32::from(c) / 255.0);
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let d = max - min;
    if max <= 0.0 || d <= 0.0 {
        return (0.0, 0.0);
    }
    let h = if max == r {
        60.0 * ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / d + 2.0)
    } else {
        60.0 * ((r - g) / d + 4.0)
    };
    (h, d / max)
}

/// The hue of a part's colour (linear RGB; hue survives the sRGB encoding and the shading).
fn part_hue(kind: PartKind) -> f32 {
    let c = part_colour(kind, None, 0.0).map(|v| (v.clamp(0.0, 1.0) * 255.0) as u8);
    hue_saturation(&c).0
}

/// Pixels of `rgba` within 12° of `hue` and clearly coloured.
fn pixels_of_hue(rgba: &[u8], hue: f32) -> usize {
    rgba.chunks_exact(4)
        .filter(|p| {
            let (h, s) = hue_saturation(p);
            let off = (h - hue).abs();
            s > 0.35 && p[..3].iter().any(|&c| c > 40) && off.min(360.0 - off) < 12.0
        })
        .count()
}

fn read_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect(),
        other => panic!("screenshot colour type {other:?}"),
    };
    (info.width, info.height, rgba)
}

#[test]
fn the_page_runs_the_app_in_headless_chromium() {
    let dir = tempfile::tempdir().expect("temp dir");
    let site = dir.path().join("site");
    let shot = dir.path().join("page.png");
    run(
        "tools/build_web.sh",
        Command::new("bash")
            .arg(root().join("tools/build_web.sh"))
            .arg(&site)
            // Its own target folder: the wasm build neither waits on nor clobbers this one's.
            .env("CARGO_TARGET_DIR", root().join("target/web")),
    );
    for file in ["index.html", "quadgait.js", "quadgait_bg.wasm"] {
        assert!(site.join(file).is_file(), "the build wrote no {file}");
    }
    let summary = run(
        "tools/web_check.py",
        Command::new(python())
            .arg(root().join("tools/web_check.py"))
            .arg("--site")
            .arg(&site)
            .arg("--screenshot")
            .arg(&shot)
            .args(["--measure-s", "5"]),
    );
    let summary = summary.trim();
    // The script checked the state and the step rate; the figures it measured are sane.
    assert!(number(summary, "sim_rate") > 0.0, "{summary}");
    assert!(number(summary, "frame_ms") > 0.0, "{summary}");
    assert!(number(summary, "t_s") > 1.0, "{summary}");

    let (w, h, rgba) = read_png(&shot);
    // The page's viewport: the 1280-wide window less the headless browser's own chrome.
    assert!(w == 1280 && h >= 600, "the screenshot is {w}x{h}");
    // Not blank: many distinct colours, not one background.
    let mut colours: Vec<[u8; 3]> = rgba
        .chunks_exact(4)
        .step_by(7)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 200,
        "only {} distinct colours: a blank page",
        colours.len()
    );
    // The robot drawn: its body's teal and its weight's purple, which only the scene has.
    for (kind, least) in [(PartKind::Body, 400), (PartKind::Weight, 50)] {
        let n = pixels_of_hue(&rgba, part_hue(kind));
        assert!(
            n >= least,
            "{n} pixels of the {kind:?}'s hue ({:.0}°) in the screenshot, fewer than {least}: {summary}",
            part_hue(kind)
        );
    }
    // The scene in the page's colours is the window's: the floor's two tile shades (the two
    // commonest colours at the view's top left) are among a native capture's three commonest
    // there, within 6 levels (once 37 levels dark, when the page's view was an egui image).
    let native = native_floor_capture(dir.path());
    let region = [20, 40, 300, 120];
    let native_floor = commonest(&native.rgba, native.width, region, 3);
    for tile in commonest(&rgba, w, region, 2) {
        assert!(
            native_floor
                .iter()
                .any(|n| (0..3).all(|i| tile[i].abs_diff(n[i]) <= 6)),
            "the page's floor has {tile:?}, the window's {native_floor:?}"
        );
    }
}

/// The app drawn natively (the offscreen capture, panels included) at the page's width.
fn native_floor_capture(dir: &Path) -> quadgait::render::offscreen::Image {
    let out = dir.join("native.png");
    let spec = quadgait::app::capture::CaptureSpec {
        times_s: vec![3.0],
        size: (1280, 657),
        preset: quadgait::render::CameraPreset::ThreeQuarter,
        with_ui: true,
        out: out.clone(),
        fps: 10.0,
        plot_span_s: Some(20.0),
    };
    let robot = quadgait::model::Robot::load_default().expect("robot");
    let params = quadgait::controller::GaitParams::PAPER_WALK;
    let script = quadgait::run::script::Script::default();
    quadgait::app::capture::capture(&robot, params, &script, &spec).expect("captures");
    quadgait::render::offscreen::Image::load_png(&out).expect("png")
}

/// The `n` commonest colours in `region` (x0, y0, x1, y1) of an RGBA image `width` wide.
fn commonest(rgba: &[u8], width: u32, region: [u32; 4], n: usize) -> Vec<[u8; 3]> {
    let [x0, y0, x1, y1] = region;
    let mut counts = std::collections::HashMap::<[u8; 3], usize>::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let i = ((y * width + x) * 4) as usize;
            *counts
                .entry([rgba[i], rgba[i + 1], rgba[i + 2]])
                .or_default() += 1;
        }
    }
    let mut by_count: Vec<([u8; 3], usize)> = counts.into_iter().collect();
    by_count.sort_unstable_by_key(|&(c, k)| (std::cmp::Reverse(k), c));
    by_count.into_iter().take(n).map(|(c, _)| c).collect()
}
