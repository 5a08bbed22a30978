//! The offscreen renderer, for real on whatever adapter wgpu finds — in CI Mesa's lavapipe
//! (software Vulkan, installed by `.ci/run`). No test here skips when there is no adapter: it fails.

use crate::common::assert_clean_failure;
use std::path::{Path, PathBuf};
use std::process::Command;

use glam::Vec3;
use quadgait::app::capture::{
    CaptureSpec, OffscreenScene, camera_for, capture, capture_times, simulate_to_times,
};
use quadgait::controller::GaitParams;
use quadgait::model::Robot;
use quadgait::render::offscreen::Image;
use quadgait::render::{Camera, CameraPreset};
use quadgait::run::script::Script;
use quadgait::sim::Snapshot;

fn paper_walk() -> GaitParams {
    GaitParams {
        theta_deg: 0.99,
        t1_ms: 20.0,
        sigma_ms_per_n: 8.0,
    }
}

fn snapshots_at(robot: &Robot, times: &[f64]) -> Vec<Snapshot> {
    let mut out = Vec::new();
    simulate_to_times(robot, paper_walk(), times, |_, s| {
        out.push(s.clone());
        Ok(())
    })
    .expect("simulates");
    out
}

/// A robot pixel is a saturated one: every part is a saturated colour, while the floor, its
/// grid, the shadow and the sky are all near grey (saturation < 0.2).
fn is_robot(p: [u8; 4]) -> bool {
    let max = p[0].max(p[1]).max(p[2]) as f32;
    let min = p[0].min(p[1]).min(p[2]) as f32;
    max > 20.0 && (max - min) / max > 0.35
}

/// The robot's bounding box (every mesh vertex where the snapshot puts it), projected to pixels:
/// (x0, y0, x1, y1).
fn projected_box(robot: &Robot, snap: &Snapshot, cam: &Camera, size: (u32, u32)) -> [f32; 4] {
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for part in &snap.parts {
        for v in &robot.mesh(part.kind).vertices {
            let w = part.pose.transform_point3(*v);
            lo = lo.min(w);
            hi = hi.max(w);
        }
    }
    let vp = cam.view_proj(size.0 as f32 / size.1 as f32);
    let mut b = [f32::MAX, f32::MAX, f32::MIN, f32::MIN];
    for i in 0..8 {
        let c = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        let p = vp.project_point3(c);
        let (x, y) = (
            (p.x * 0.5 + 0.5) * size.0 as f32,
            (0.5 - p.y * 0.5) * size.1 as f32,
        );
        b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
    }
    b
}

fn mean_abs_diff(a: &Image, b: &Image) -> f64 {
    let sum: u64 = a
        .rgba
        .iter()
        .zip(&b.rgba)
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    sum as f64 / a.rgba.len() as f64
}

/// Fraction of pixels whose largest channel difference exceeds `threshold`.
fn fraction_over(a: &Image, b: &Image, threshold: u8) -> f64 {
    let n = a
        .rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > threshold))
        .count();
    n as f64 / (a.width * a.height) as f64
}

#[test]
fn a_captured_frame_has_the_requested_size() {
    let robot = Robot::load_default().expect("robot");
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("f.png");
    let spec = CaptureSpec {
        times_s: vec![0.5],
        size: (203, 117),
        preset: CameraPreset::Side,
        with_ui: false,
        out: out.clone(),
        fps: 10.0,
        plot_span_s: Some(20.0),
    };
    let written = capture(&robot, paper_walk(), &Script::default(), &spec).expect("captures");
    assert_eq!(written, vec![out.clone()]);
    let img = Image::load_png(&out).expect("a PNG");
    // 203 px rows are 812 bytes, not a multiple of 256: the readback must unpad them.
    assert_eq!((img.width, img.height), (203, 117));
    assert_eq!(img.rgba.len(), 203 * 117 * 4);
}

#[test]
fn the_robot_is_where_the_camera_says_and_background_elsewhere() {
    let robot = Robot::load_default().expect("robot");
    let snap = &snapshots_at(&robot, &[2.0])[0];
    let size = (320, 180);
    let mut scene = OffscreenScene::new(&robot, size).expect("an adapter");
    for preset in [
        CameraPreset::Side,
        CameraPreset::ThreeQuarter,
        CameraPreset::Top,
    ] {
        let cam = camera_for(preset, snap);
        let img = scene.draw(snap, cam);
        let [x0, y0, x1, y1] = projected_box(&robot, snap, &cam, size);
        assert!(
            x0 > 0.0 && y0 > 0.0 && x1 < size.0 as f32 && y1 < size.1 as f32,
            "{preset:?}: box {x0},{y0},{x1},{y1} in frame"
        );
        let (mut inside, mut robot_inside, mut robot_outside, mut outside) = (0, 0, 0, 0);
        for y in 0..size.1 {
            for x in 0..size.0 {
                let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
                // One pixel of slack for MSAA edges.
                let within = fx >= x0 - 1.0 && fx <= x1 + 1.0 && fy >= y0 - 1.0 && fy <= y1 + 1.0;
                let r = is_robot(img.pixel(x, y));
                match (within, r) {
                    (true, true) => robot_inside += 1,
                    (true, false) => inside += 1,
                    (false, true) => robot_outside += 1,
                    (false, false) => outside += 1,
                }
            }
        }
        let coverage = robot_inside as f64 / (robot_inside + inside) as f64;
        let stray = robot_outside as f64 / (robot_outside + outside) as f64;
        // A box around a legged body is mostly its silhouette's gaps; 15 % is well below what any
        // view gives (25–60 %) and far above a frame without the robot (0).
        assert!(
            coverage > 0.15,
            "{preset:?}: robot covers {coverage:.3} of its box"
        );
        assert!(
            stray < 0.002,
            "{preset:?}: {stray:.4} of the background looks like robot"
        );
    }
}

#[test]
fn a_frame_at_another_time_differs() {
    let robot = Robot::load_default().expect("robot");
    let snaps = snapshots_at(&robot, &[2.0, 2.3]);
    let mut scene = OffscreenScene::new(&robot, (240, 135)).expect("an adapter");
    // The same camera for both, so only the robot's pose changes.
    let cam = camera_for(CameraPreset::Side, &snaps[0]);
    let a = scene.draw(&snaps[0], cam);
    let b = scene.draw(&snaps[1], cam);
    let again = scene.draw(&snaps[0], cam);
    assert_eq!(a, again, "the same snapshot draws the same pixels");
    assert!(
        fraction_over(&a, &b, 32) > 0.002,
        "legs moved: {:.4} of pixels changed",
        fraction_over(&a, &b, 32)
    );
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// Compares with `tests/golden/three_quarter_160x90.png`. Tolerance: mean channel difference
/// ≤ 1.5/255 and ≤ 1 % of pixels differing by more than 24/255 in any channel (rasterisers
/// differ at MSAA edges; a moved leg or a changed colour exceeds both). On failure the frame
/// and a diff image are written to `target/render-golden/`. `QUADGAIT_BLESS=1` rewrites the golden.
#[test]
fn the_golden_frame_matches() {
    let robot = Robot::load_default().expect("robot");
    let snap = &snapshots_at(&robot, &[3.0])[0];
    let mut scene = OffscreenScene::new(&robot, (160, 90)).expect("an adapter");
    let img = scene.draw(snap, camera_for(CameraPreset::ThreeQuarter, snap));
    let golden = golden_dir().join("three_quarter_160x90.png");
    if std::env::var_os("QUADGAIT_BLESS").is_some() {
        img.save_png(&golden).expect("writes golden");
        return;
    }
    let want = Image::load_png(&golden).expect("golden exists (QUADGAIT_BLESS=1 makes it)");
    assert_eq!((want.width, want.height), (img.width, img.height));
    let mean = mean_abs_diff(&img, &want);
    let over = fraction_over(&img, &want, 24);
    if mean > 1.5 || over > 0.01 {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/render-golden");
        std::fs::create_dir_all(&dir).expect("diff dir");
        img.save_png(&dir.join("actual.png")).expect("writes");
        let diff = Image {
            width: img.width,
            height: img.height,
            rgba: img
                .rgba
                .chunks_exact(4)
                .zip(want.rgba.chunks_exact(4))
                .flat_map(|(p, q)| {
                    let d = (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
                    [d.saturating_mul(4), 0, 0, 255]
                })
                .collect(),
        };
        diff.save_png(&dir.join("diff.png")).expect("writes");
        panic!(
            "frame differs from the golden: mean {mean:.2}/255, {:.2} % of pixels over 24; see {}",
            over * 100.0,
            dir.display()
        );
    }
}

fn quadgait() -> Command {
    Command::new(env!("CARGO_BIN_EXE_quadgait"))
}

#[test]
fn capture_cli_writes_a_numbered_sequence() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("seq.png");
    let o = quadgait()
        .args([
            "capture",
            "--at-s",
            "0.2",
            "--every-s",
            "0.2",
            "--until-s",
            "0.6",
        ])
        .args(["--size", "64x48", "--camera", "front", "--no-ui", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(capture_times(0.2, Some((0.2, 0.6))).len(), 3);
    for i in 0..3 {
        let img = Image::load_png(&dir.path().join(format!("seq_{i:04}.png"))).expect("frame");
        assert_eq!((img.width, img.height), (64, 48));
    }
    assert!(!dir.path().join("seq_0003.png").exists());
}

#[test]
fn no_adapter_is_one_clear_line_and_a_failure() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = quadgait()
        .args(["capture", "--at-s", "0", "--size", "32x32", "--out"])
        .arg(dir.path().join("x.png"))
        // Vulkan only, with no driver to load: no adapter at all.
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", dir.path().join("none.json"))
        .env("VK_DRIVER_FILES", dir.path().join("none.json"))
        .output()
        .expect("runs");
    // One line that says how to get an adapter.
    assert_clean_failure(&o, 1, "mesa-vulkan-drivers");

    let o = quadgait()
        .args(["bench", "--render", "--size", "32x32", "--frames", "1"])
        .env("WGPU_ADAPTER_NAME", "no-such-adapter-anywhere")
        .output()
        .expect("runs");
    assert_clean_failure(&o, 1, "no-such-adapter-anywhere");
}

#[test]
fn bench_render_reports_a_median() {
    let o = quadgait()
        .args(["bench", "--render", "--size", "96x64", "--frames", "3"])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let last = out.lines().last().unwrap_or_default();
    let ms: f64 = last
        .strip_prefix("ms_per_frame: ")
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("last line is `ms_per_frame: <median>`: {out}"));
    assert!(ms > 0.0 && ms.is_finite());
    assert!(out.contains("triangles"), "{out}");
}

#[test]
fn capture_without_no_ui_includes_the_panels() {
    let robot = Robot::load_default().expect("robot");
    let dir = tempfile::tempdir().expect("tempdir");
    let (ui_png, bare_png) = (dir.path().join("ui.png"), dir.path().join("bare.png"));
    for (path, with_ui) in [(&ui_png, true), (&bare_png, false)] {
        let spec = CaptureSpec {
            times_s: vec![3.0],
            size: (1024, 640),
            preset: CameraPreset::ThreeQuarter,
            with_ui,
            out: path.clone(),
            fps: 10.0,
            plot_span_s: Some(20.0),
        };
        capture(&robot, paper_walk(), &Script::default(), &spec).expect("captures");
    }
    let (ui, bare) = (
        Image::load_png(&ui_png).expect("png"),
        Image::load_png(&bare_png).expect("png"),
    );
    // The controls panel (right, 300 px) is egui's flat dark fill where the bare frame has floor.
    let panel = ui.pixel(1000, 310);
    // Beside the Simulation heading and its buttons, the panel has nothing drawn on it.
    let flat = (950..1022)
        .step_by(3)
        .flat_map(|x| (290..335).step_by(3).map(move |y| (x, y)))
        .filter(|&(x, y)| ui.pixel(x, y) == panel)
        .count();
    assert!(
        flat > 300,
        "a flat panel on the right: {flat} matching pixels"
    );
    assert!(
        panel[0] < 80 && panel[1] < 80 && panel[2] < 80,
        "egui's dark panel: {panel:?}"
    );
    assert_ne!(
        bare.pixel(1000, 310),
        panel,
        "the bare frame has no panel there"
    );
    // The plots along the bottom have coloured data in them.
    let coloured = (60..680)
        .step_by(2)
        .flat_map(|x| (420..620).step_by(2).map(move |y| (x, y)))
        .filter(|&(x, y)| is_robot(ui.pixel(x, y)))
        .count();
    assert!(coloured > 200, "plot markers drawn: {coloured}");
}

/// The app draws its 3D view as an underlay: the same pixels the scene renders alone, with no
/// colour conversion on the way (through an egui image they came out about 44 levels darker).
#[test]
fn the_apps_3d_view_is_the_scene_in_its_own_colours() {
    let robot = Robot::load_default().expect("robot");
    let dir = tempfile::tempdir().expect("tempdir");
    // At 1280×720 the view is the 980 px left of the 300 px controls, under the status bar.
    let (view_w, view_h) = (980, 365);
    let shot = |name: &str, size, with_ui| {
        let out = dir.path().join(name);
        let spec = CaptureSpec {
            times_s: vec![3.0],
            size,
            preset: CameraPreset::ThreeQuarter,
            with_ui,
            out: out.clone(),
            fps: 10.0,
            plot_span_s: Some(20.0),
        };
        capture(&robot, paper_walk(), &Script::default(), &spec).expect("captures");
        Image::load_png(&out).expect("png")
    };
    let app = shot("app.png", (1280, 720), true);
    let bare = shot("bare.png", (view_w, view_h), false);
    let app = &app;
    let view_at = |top: u32| Image {
        width: view_w,
        height: view_h,
        rgba: (top..top + view_h)
            .flat_map(|y| (0..view_w).flat_map(move |x| app.pixel(x, y)))
            .collect(),
    };
    let view_at = &view_at;
    let (diff, top) = (20..=30)
        .map(|top| (mean_abs_diff(&view_at(top), &bare), top))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("offsets");
    assert!(
        diff <= 1.0,
        "the view (best at y = {top}) differs from the scene alone by {diff:.2} levels on average"
    );
}

#[test]
fn capture_refuses_a_format_it_does_not_write() {
    let dir = tempfile::tempdir().expect("tempdir");
    for name in ["x.jpg", "x.webm", "x"] {
        let out = dir.path().join(name);
        let o = quadgait()
            .args(["capture", "--at-s", "0", "--size", "32x32", "--out"])
            .arg(&out)
            .output()
            .expect("runs");
        assert_clean_failure(&o, 2, ".gif or .mp4");
        assert!(!out.exists(), "{name}: nothing written");
    }
    assert!(
        std::fs::read_dir(dir.path()).expect("dir").next().is_none(),
        "no frames either"
    );
}
