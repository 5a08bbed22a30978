//! Offscreen frames of a simulation: simulate headless to a time, draw the scene with the same
//! [`Renderer`] the window uses (and, unless `--no-ui`, the app's panels through the same
//! [`Compositor`]), read it back, write PNGs. `quadgait capture` and `quadgait bench --render`
//! run through here.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result, bail};

use crate::app::ui::UiState;
use crate::app::ui::compose::{Compositor, draw_ui_offscreen};
use crate::app::worker::{Speed, Status, Telemetry};
use crate::render::offscreen::{Gpu, Image, OFFSCREEN_FORMAT, OffscreenTarget};
use crate::render::{Camera, CameraPreset, Frame, Renderer};
use quadgait_core::analysis::CurrentGait;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;
use quadgait_core::sim::{Simulation, Snapshot, StepSample};
use quadgait_run::output::clip::{ClipFormat, ClipWriter};
use quadgait_run::run::script::Script;
use quadgait_run::run::session::Session;

/// The scene renderer on a headless device, with its offscreen target.
pub struct OffscreenScene {
    /// The device.
    pub gpu: Gpu,
    /// The renderer.
    pub renderer: Renderer,
    target: OffscreenTarget,
}

impl OffscreenScene {
    /// A headless device and a renderer of `robot` drawing `size` frames.
    pub fn new(robot: &Robot, size: (u32, u32)) -> Result<Self> {
        let gpu = Gpu::headless()?;
        let renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT, robot);
        let target = OffscreenTarget::new(&gpu.device, size);
        Ok(OffscreenScene {
            gpu,
            renderer,
            target,
        })
    }

    /// Draws one frame and reads it back.
    pub fn draw(&mut self, snapshot: &Snapshot, camera: Camera) -> Image {
        let Gpu { device, queue, .. } = &self.gpu;
        let frame = Frame { snapshot, camera };
        self.renderer
            .draw_to(device, queue, &self.target, &frame, true);
        self.target.read(device)
    }
}

/// The camera of a preset, following the robot in `snapshot`.
pub fn camera_for(preset: CameraPreset, snapshot: &Snapshot) -> Camera {
    let mut cam = Camera::preset(preset, snapshot.body_position_m);
    cam.track(snapshot.body_position_m);
    cam
}

/// The times to capture at: `at_s`, then every `every_s` up to `until_s` (inclusive, to 1 µs).
pub fn capture_times(at_s: f64, every: Option<(f64, f64)>) -> Vec<f64> {
    match every {
        None => vec![at_s],
        Some((every_s, until_s)) => {
            let n = ((until_s - at_s) / every_s + 1e-6).floor().max(0.0) as u64;
            (0..=n).map(|i| at_s + i as f64 * every_s).collect()
        }
    }
}

/// The file of frame `i` of a sequence: `frame.png` → `frame_0007.png`.
pub fn sequence_path(out: &Path, i: usize) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or("frame".into(), |s| s.to_string_lossy());
    let ext = out
        .extension()
        .map_or("png".into(), |s| s.to_string_lossy());
    out.with_file_name(format!("{stem}_{i:04}.{ext}"))
}

/// Simulates `params` on `robot` and hands a snapshot to `on_frame` at each of `times_s`
/// (ascending). Stops with an error if the simulation diverges; frames already handed over stay.
pub fn simulate_to_times(
    robot: &Robot,
    params: GaitParams,
    times_s: &[f64],
    on_frame: impl FnMut(usize, &Snapshot) -> Result<()>,
) -> Result<()> {
    let mut on_frame = on_frame;
    simulate_session(
        robot,
        params,
        &Script::default(),
        times_s,
        |_| {},
        |i, session| on_frame(i, &session.sim().snapshot()),
    )
}

/// [`simulate_to_times`] as a [`Session`] running `script`, handing every step's sample to
/// `on_sample` and the session itself (its snapshot, analysis and events) to `on_frame`. Frame
/// times are on the simulation's clock.
pub fn simulate_session(
    robot: &Robot,
    params: GaitParams,
    script: &Script,
    times_s: &[f64],
    mut on_sample: impl FnMut(&StepSample),
    mut on_frame: impl FnMut(usize, &Session) -> Result<()>,
) -> Result<()> {
    let mut session = Session::start(robot, params, script.clone())?;
    for (i, &t) in times_s.iter().enumerate() {
        let steps = (t / session.sim().dt_s()).round() as u64;
        while session.sim().step_index() < steps {
            let s = session
                .step()
                .with_context(|| format!("simulating to {t} s for frame {i}"))?;
            on_sample(&s);
        }
        on_frame(i, &session)?;
    }
    Ok(())
}

/// What `quadgait capture` draws and where it writes it.
#[derive(Clone, Debug)]
pub struct CaptureSpec {
    /// Frame times, seconds on the simulation's clock, ascending.
    pub times_s: Vec<f64>,
    /// Frame size, pixels.
    pub size: (u32, u32),
    /// The camera, following the robot.
    pub preset: CameraPreset,
    /// The whole app frame (panels, plots, gait band) rather than the 3D view alone.
    pub with_ui: bool,
    /// A PNG (a numbered sequence for several times), or a `.gif`/`.mp4` clip.
    pub out: PathBuf,
    /// A clip's frames per second.
    pub fps: f64,
    /// The plots' time span (`None`: the whole run), as the app's span buttons set it.
    pub plot_span_s: Option<f64>,
}

/// Where captured frames go: PNG files, or one clip.
enum FrameSink {
    Png { out: PathBuf, sequence: bool },
    Clip(ClipWriter),
}

impl FrameSink {
    fn of(spec: &CaptureSpec) -> Result<Self> {
        Ok(match ClipFormat::of(&spec.out) {
            Some(_) => FrameSink::Clip(ClipWriter::create(&spec.out, spec.size, spec.fps)?),
            None => FrameSink::Png {
                out: spec.out.clone(),
                sequence: spec.times_s.len() > 1,
            },
        })
    }

    /// Writes frame `i`; returns the PNG it wrote, if it wrote one.
    fn write(&mut self, i: usize, image: &Image) -> Result<Option<PathBuf>> {
        match self {
            FrameSink::Png { out, sequence } => {
                let path = if *sequence {
                    sequence_path(out, i)
                } else {
                    out.clone()
                };
                image.save_png(&path)?;
                Ok(Some(path))
            }
            FrameSink::Clip(clip) => {
                clip.write_frame(&image.rgba)?;
                Ok(None)
            }
        }
    }

    /// Finishes a clip; returns the files written.
    fn finish(self, mut pngs: Vec<PathBuf>, spec: &CaptureSpec) -> Result<Vec<PathBuf>> {
        if let FrameSink::Clip(clip) = self {
            clip.finish()?;
            pngs.push(spec.out.clone());
        }
        Ok(pngs)
    }
}

/// `quadgait capture`: the frames of `spec`, the 3D view alone or (`with_ui`) the whole app frame
/// with its panels, plots, gait band and force arrows, of `params` on `robot` run by `script`.
/// Returns the files written.
pub fn capture(
    robot: &Robot,
    params: GaitParams,
    script: &Script,
    spec: &CaptureSpec,
) -> Result<Vec<PathBuf>> {
    if spec.times_s.is_empty() {
        bail!("no frame times");
    }
    let mut frames = FrameSink::of(spec)?;
    let mut written = Vec::new();
    if !spec.with_ui {
        let mut scene = OffscreenScene::new(robot, spec.size)?;
        simulate_session(
            robot,
            params,
            script,
            &spec.times_s,
            |_| {},
            |i, session| {
                let snap = &session.sim().snapshot();
                let image = scene.draw(snap, camera_for(spec.preset, snap));
                written.extend(frames.write(i, &image)?);
                Ok(())
            },
        )?;
        return frames.finish(written, spec);
    }
    let gpu = Gpu::headless()?;
    let mut compositor = Compositor::new(&gpu, OFFSCREEN_FORMAT, robot);
    let ctx = egui::Context::default();
    crate::app::ui::install_fonts(&ctx);
    let mut state = UiState::new(params, robot.config.controller.contact_threshold_n);
    state.offscreen = true;
    state.set_robot(&robot.config);
    state.camera = Camera::preset(spec.preset, glam::Vec3::ZERO);
    state.span_s = spec.plot_span_s;
    // The samples since the last frame; the UI takes them, and what else happened since, as the
    // window takes the worker's telemetry.
    let samples = std::cell::RefCell::new(Vec::new());
    let mut published = Published::default();
    simulate_session(
        robot,
        params,
        script,
        &spec.times_s,
        |s| samples.borrow_mut().push(*s),
        |i, session| {
            state.absorb(published.telemetry(session, samples.take()));
            // The sliders show the parameters the changes so far have set.
            state.set_params_applied(session.sim().params());
            let image = draw_ui_offscreen(&gpu, &mut compositor, &ctx, &mut state, spec.size);
            written.extend(frames.write(i, &image)?);
            Ok(())
        },
    )?;
    frames.finish(written, spec)
}

/// How much of a session's cycles and events a capture has handed to its UI already.
#[derive(Default)]
struct Published {
    cycles: usize,
    events: usize,
}

impl Published {
    /// What the worker would publish of `session` now, with the `samples` since the last frame.
    fn telemetry(&mut self, session: &Session, samples: Vec<StepSample>) -> Telemetry {
        let analyzer = session.analyzer();
        let cycles = analyzer.cycles()[self.cycles..].to_vec();
        let events = session.events()[self.events..].to_vec();
        self.cycles = analyzer.cycles().len();
        self.events = session.events().len();
        Telemetry {
            run_id: 0,
            snapshot: session.sim().snapshot(),
            samples,
            params: session.sim().params(),
            status: Status::Running,
            speed: Speed::RealTime(1.0),
            real_time_factor: 0.0,
            steps_per_s: 0.0,
            gait: CurrentGait::of(analyzer),
            notices: Vec::new(),
            cycles,
            events,
            fast_forward: false,
            keyframes: Vec::new(),
        }
    }
}

/// What `bench --render` measured.
#[derive(Clone, Debug)]
pub struct RenderBench {
    /// Milliseconds per frame (draw + readback), sorted.
    pub ms_per_frame: Vec<f64>,
    /// Triangles drawn per frame.
    pub triangles: u32,
    /// The adapter.
    pub adapter: String,
    /// The 4× MSAA rectangle of the last frame.
    pub msaa_rect: Option<crate::render::PixelRect>,
}

impl RenderBench {
    /// The median frame time.
    pub fn median_ms(&self) -> f64 {
        self.ms_per_frame[self.ms_per_frame.len() / 2]
    }
}

/// Draws and reads back `frames` frames of the robot walking (one simulation step between
/// frames, so every frame's poses differ), after 3 unmeasured warm-up frames.
pub fn bench_render(
    robot: &Robot,
    params: GaitParams,
    size: (u32, u32),
    frames: u32,
) -> Result<RenderBench> {
    let mut scene = OffscreenScene::new(robot, size)?;
    let mut sim = Simulation::new(robot, params)?;
    for _ in 0..200 {
        sim.step()?;
    }
    let mut ms = Vec::new();
    for i in 0..frames + 3 {
        sim.step()?;
        let snap = sim.snapshot();
        let cam = camera_for(CameraPreset::ThreeQuarter, &snap);
        let start = Instant::now();
        let image = scene.draw(&snap, cam);
        let elapsed = start.elapsed().as_secs_f64() * 1e3;
        std::hint::black_box(image);
        if i >= 3 {
            ms.push(elapsed);
        }
    }
    ms.sort_by(f64::total_cmp);
    Ok(RenderBench {
        ms_per_frame: ms,
        triangles: scene.renderer.triangles_per_frame(),
        adapter: scene.gpu.describe(),
        msaa_rect: scene.renderer.msaa_rect(),
    })
}
