//! The interactive app: a winit window whose wgpu surface shows the egui panels of [`crate::app::ui`]
//! around the 3D scene, with the simulation on a [`Worker`] thread. This module owns only the
//! window glue — events, the surface and its recovery (resize, minimise to 0×0, lost/outdated
//! surface), turning UI actions into worker commands — and never steps the physics itself.

pub mod capture;
pub mod frame_times;
pub mod record;
mod surface;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod worker;

use std::path::PathBuf;
use std::sync::Arc;
use web_time::Instant;

use anyhow::{Context, Result};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::window::{Window, WindowId};

use crate::app::ui::compose::{Compositor, ms_since};
use crate::app::ui::{Action, UiState};
// In a browser there are no threads: the simulation runs in the frame loop, the same worker
// state driven by `take` (worker/local.rs), under the same name here.
#[cfg(target_arch = "wasm32")]
use crate::app::worker::LocalWorker as Worker;
#[cfg(not(target_arch = "wasm32"))]
use crate::app::worker::Worker;
use crate::app::worker::{Command, WorkerStart};
use crate::render::offscreen::Gpu;
use quadgait_core::controller::GaitParams;
use quadgait_core::model::Robot;

/// How the app starts.
#[derive(Clone, Debug)]
pub struct AppOptions {
    /// The sliders' start values.
    pub params: GaitParams,
    /// Paused or not, the speed, the warm start and script, the export's robot record.
    pub start: WorkerStart,
    /// Window size in logical pixels.
    pub size: (u32, u32),
    /// Open fullscreen (F11 toggles).
    pub fullscreen: bool,
    /// The panels' zoom factor (egui's `zoom_factor`): 1.25–1.5 reads from the back of a room.
    pub ui_scale: f32,
    /// Quit after this many frames (tests, demos).
    pub exit_after_frames: Option<u64>,
    /// Write the last composited frame here on exit.
    pub screenshot: Option<PathBuf>,
    /// Record the window from its first frame to this clip (`.gif`, `.mp4`), as the record
    /// button does; written when the app exits.
    pub record: Option<PathBuf>,
    /// With `exit_after_frames`: report where the frame time went, part by part.
    pub report_frame_times: bool,
    /// Scrub back to this simulated time (s, as the time slider shows it) once the run has
    /// passed it by a second, as dragging the slider does: scripts and screenshots of the view.
    pub scrub_to_s: Option<f64>,
    /// The plots' span at start (`None`: the whole run).
    pub plot_span_s: Option<f64>,
    /// The overlays switched on at start.
    pub overlays: crate::app::ui::inspect::Overlays,
}

#[derive(Debug)]
enum UserEvent {
    /// The worker published telemetry.
    Telemetry,
}

struct Gfx {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    compositor: Compositor,
    egui_state: egui_winit::State,
    /// Where frames are read back from the surface, made at the first read of its size.
    surface_readback: Option<crate::render::offscreen::Readback>,
}

struct App {
    robot: Robot,
    options: AppOptions,
    proxy: EventLoopProxy<UserEvent>,
    worker: Option<Worker>,
    ui: UiState,
    ctx: egui::Context,
    gfx: Option<Gfx>,
    frames: u64,
    last_frame: Option<Instant>,
    screenshot_requested: bool,
    error: Option<anyhow::Error>,
    /// Every frame's interval and parts, for the summary printed on exit.
    frame_times: frame_times::FrameTimes,
    /// The clip being recorded.
    recorder: Option<record::Recorder>,
    /// The page's GPU while its promise is pending (web.rs).
    #[cfg(target_arch = "wasm32")]
    starting: Option<web::Starting>,
}

/// How the window's run ended: the lines to report (a finished clip, the frame-time summary of
/// `exit_after_frames`) and the failure that closed it, if one did.
#[derive(Debug)]
pub struct AppEnd {
    /// One line each, for the command line to print.
    pub report: Vec<String>,
    /// What closed the window, if it was a failure.
    pub error: Option<anyhow::Error>,
}

/// Runs the app until the window closes (or `exit_after_frames`). No display → an error that
/// says what to do instead.
pub fn run(robot: Robot, options: AppOptions) -> Result<AppEnd> {
    let event_loop = EventLoop::<UserEvent>::with_user_event()
        .build()
        .map_err(|e| {
            // winit's text starts with the source location of the failure; keep only the reason.
            let text = e.to_string();
            let why = text
                .rsplit_once(": ")
                .map_or(text.as_str(), |(_, why)| why)
                .trim_end_matches(['.', ')']);
            anyhow::anyhow!(
                "cannot open a window ({why}); without a display use `quadgait run` or \
             `quadgait capture`, or a virtual display: `xvfb-run quadgait`"
            )
        })?;
    let mut app = App::new(robot, options, event_loop.create_proxy());
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    // Joins the simulation thread before returning; a clip being recorded is finished.
    drop(app.worker.take());
    let mut report = Vec::new();
    if let Some(r) = app.recorder.take() {
        report.push(r.finish());
    }
    if app.options.exit_after_frames.is_some() {
        report.push(app.summary());
        if app.options.report_frame_times {
            report.extend(app.frame_times.report());
        }
    }
    Ok(AppEnd {
        report,
        error: app.error.take(),
    })
}

impl App {
    fn new(robot: Robot, options: AppOptions, proxy: EventLoopProxy<UserEvent>) -> App {
        let mut ui = UiState::new(options.params, robot.config.controller.contact_threshold_n);
        ui.set_robot(&robot.config);
        let ctx = egui::Context::default();
        crate::app::ui::install_fonts(&ctx);
        ui.ui_scale = options.ui_scale;
        ui.span_s = options.plot_span_s;
        ui.overlays = options.overlays;
        App {
            robot,
            options,
            proxy,
            worker: None,
            ui,
            ctx,
            gfx: None,
            frames: 0,
            last_frame: None,
            screenshot_requested: false,
            error: None,
            frame_times: frame_times::FrameTimes::default(),
            recorder: None,
            #[cfg(target_arch = "wasm32")]
            starting: None,
        }
    }

    /// One line for scripted runs: frame times and what the simulation did meanwhile.
    fn summary(&self) -> String {
        let median = self.frame_times.median_ms();
        let (w, h) = self
            .gfx
            .as_ref()
            .map_or((0, 0), |g| (g.config.width, g.config.height));
        format!(
            "app: {} frames at {w}x{h}, frame time median {median:.1} ms; simulation at {:.2}x real time, {:.0} steps/s, t = {:.2} s",
            self.frames,
            self.ui.real_time_factor,
            self.ui.steps_per_s,
            self.ui.snapshot.as_ref().map_or(0.0, |s| s.t_s)
        )
    }

    fn create_window(&self, event_loop: &ActiveEventLoop) -> Result<Arc<Window>> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title("quadgait — gaits from T′ = T1 + N·σ′")
            .with_inner_size(winit::dpi::LogicalSize::new(w, h))
            .with_fullscreen(
                self.options
                    .fullscreen
                    .then_some(winit::window::Fullscreen::Borderless(None)),
            );
        #[cfg(target_arch = "wasm32")]
        let attributes = web::attributes(attributes);
        Ok(Arc::new(
            event_loop
                .create_window(attributes)
                .context("cannot create the window")?,
        ))
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let window = self.create_window(event_loop)?;
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: crate::render::offscreen::default_backends(),
            ..wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
                event_loop.owned_display_handle(),
            ))
        });
        let surface = instance
            .create_surface(window.clone())
            .context("cannot create a drawing surface for the window")?;
        let gpu = Gpu::from_instance(instance, Some(&surface))?;
        self.finish_init(window, surface, gpu)
    }

    /// The surface's configuration, the renderers, egui's input state and the worker, once the
    /// window has its GPU (at once natively, when the page's adapter promise resolves on the web).
    fn finish_init(
        &mut self,
        window: Arc<Window>,
        surface: wgpu::Surface<'static>,
        gpu: Gpu,
    ) -> Result<()> {
        let size = window.inner_size();
        let config = surface::surface_config(&surface, &gpu, size)?;
        if size.width > 0 && size.height > 0 {
            surface.configure(&gpu.device, &config);
        }
        let mut compositor = Compositor::new(&gpu, config.format, &self.robot);
        compositor.sync_parts = self.options.report_frame_times;
        let egui_state = egui_winit::State::new(
            self.ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.device.limits().max_texture_dimension_2d as usize),
        );
        let proxy = self.proxy.clone();
        let worker = Worker::spawn(
            self.robot.clone(),
            self.options.params,
            self.options.start.clone(),
            move || {
                let _ = proxy.send_event(UserEvent::Telemetry);
            },
        )?;
        self.ui.paused = self.options.start.paused;
        self.ui.speed = self.options.start.speed;
        self.worker = Some(worker);
        self.gfx = Some(Gfx {
            window,
            gpu,
            surface,
            config,
            compositor,
            egui_state,
            surface_readback: None,
        });
        if let Some(path) = self.options.record.clone() {
            self.start_recording(&path)?;
        }
        Ok(())
    }

    fn apply(&mut self, action: Action) {
        let Some(worker) = &self.worker else { return };
        match action {
            Action::Sim(c) => worker.send(Command::Sim(c)),
            Action::ExportCsv => {
                let t = self.ui.snapshot.as_ref().map_or(0.0, |s| s.t_s);
                worker.send(Command::ExportCsv(PathBuf::from(format!(
                    "quadgait-run-{:.2}deg-{t:.0}s.csv",
                    self.ui.params.theta_deg
                ))));
            }
            Action::Screenshot => self.screenshot_requested = true,
            Action::ToggleFullscreen => {
                if let Some(gfx) = &self.gfx {
                    let full = gfx.window.fullscreen().is_some();
                    gfx.window.set_fullscreen(
                        (!full).then_some(winit::window::Fullscreen::Borderless(None)),
                    );
                }
            }
            Action::ToggleRecord => self.toggle_record(),
            Action::Restart(r) => self.restart(r),
        }
    }

    /// `scrub_to_s`, once the run's keyframes reach a second past it; then never again.
    fn scrub_if_due(&mut self) {
        let Some(t_s) = self.options.scrub_to_s else {
            return;
        };
        let passed = |k: &quadgait_core::sim::Snapshot| k.t_s >= t_s + 1.0;
        if self.ui.timeline.keyframes.last().is_some_and(passed) {
            self.options.scrub_to_s = None;
            if let Some(pause) = self.ui.scrub_to(t_s) {
                self.apply(pause);
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            let ms = now.duration_since(last).as_secs_f64() * 1e3;
            self.frame_times.intervals_ms.push(ms);
            self.ui.frame_ms = if self.ui.frame_ms == 0.0 {
                ms
            } else {
                0.9 * self.ui.frame_ms + 0.1 * ms
            };
        }
        self.last_frame = Some(now);
        if let Some(t) = self.worker.as_ref().and_then(Worker::take) {
            self.ui.absorb(t);
        }
        self.scrub_if_due();
        let handoff_ms = ms_since(now);
        let Some(gfx) = &mut self.gfx else { return };
        let size_px = (gfx.config.width, gfx.config.height);
        let raw = gfx.egui_state.take_egui_input(&gfx.window);
        let (frame, actions, platform) =
            gfx.compositor
                .prepare_frame(&gfx.gpu, &self.ctx, raw, &mut self.ui, size_px);
        gfx.egui_state.handle_platform_output(&gfx.window, platform);
        let last = self
            .options
            .exit_after_frames
            .is_some_and(|n| self.frames + 1 >= n);
        let shot_due = self.screenshot_requested || (last && self.options.screenshot.is_some());
        let record_due = self.recorder.as_ref().is_some_and(|r| r.due());
        let (present_ms, read_ms, mut shown) = self.present(&frame, shot_due || record_due);
        let clock = Instant::now();
        if record_due {
            // The frame's pixels go to the recorder; copied only when a screenshot wants them too.
            let image = if shot_due {
                shown.clone()
            } else {
                shown.take()
            };
            self.record_frame(&frame, image);
        }
        let record_ms = ms_since(clock) + read_ms;
        self.frame_times
            .push_parts(handoff_ms, frame.times, present_ms, record_ms);
        for a in actions {
            self.apply(a);
        }
        #[cfg(target_arch = "wasm32")]
        self.page_frame();
        self.frames += 1;
        if shot_due {
            let path = match (&self.options.screenshot, self.screenshot_requested) {
                (Some(p), false) => p.clone(),
                _ => PathBuf::from(format!("quadgait-{}.png", self.frames)),
            };
            self.screenshot_requested = false;
            let msg = match self.screenshot(&frame, shown.take(), &path) {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => format!("screenshot failed: {e:#}"),
            };
            if last && let Err(e) = self.screenshot_result(&msg) {
                self.error = Some(e);
            }
            self.ui.notices.push(msg);
        }
        if let Some(gfx) = &mut self.gfx {
            gfx.compositor.finish(frame);
        }
        if last {
            event_loop.exit();
        } else if self.options.exit_after_frames.is_some() {
            // Demos and tests draw continuously rather than waiting for telemetry.
            if let Some(gfx) = &self.gfx {
                gfx.window.request_redraw();
            }
        }
    }

    /// A new run on the robot at `r.robot`, with its parameters and warm start.
    fn restart(&mut self, r: crate::app::ui::Restart) {
        let Some(worker) = &self.worker else { return };
        let robot = match quadgait_core::model::Robot::load(&r.robot) {
            Ok(robot) => robot,
            Err(e) => {
                self.ui.notices.push(format!("cannot load robot: {e}"));
                return;
            }
        };
        self.ui.set_robot(&robot.config);
        let mut provenance = quadgait_run::run::provenance::Provenance::new("app run");
        if let Err(e) = provenance.set_robot(&r.robot, &[]) {
            self.ui
                .notices
                .push(format!("the export will not record the robot: {e}"));
        }
        let params = r.params.unwrap_or(self.ui.params);
        self.ui.set_params_applied(params);
        self.ui.notices.push(if r.warm_start_s > 0.0 {
            format!(
                "robot {}, simulating {:.0} s first…",
                r.robot.display(),
                r.warm_start_s
            )
        } else {
            format!("robot {}", r.robot.display())
        });
        worker.send(Command::LoadRobot {
            robot: Box::new(robot.clone()),
            provenance: Box::new(provenance),
            params,
            script: quadgait_run::run::script::Script {
                events: Vec::new(),
                warm_start_s: r.warm_start_s,
            },
        });
        self.robot = robot;
    }

    fn screenshot_result(&self, msg: &str) -> Result<()> {
        if msg.starts_with("wrote") {
            Ok(())
        } else {
            Err(anyhow::anyhow!("{msg}"))
        }
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        event_loop.set_control_flow(ControlFlow::Wait);
        #[cfg(not(target_arch = "wasm32"))]
        let started = self.init(event_loop);
        #[cfg(target_arch = "wasm32")]
        let started = self.start_page(event_loop);
        if let Err(e) = started {
            self.error = Some(e);
            event_loop.exit();
            return;
        }
        if let Some(gfx) = &self.gfx {
            gfx.window.request_redraw();
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, _: UserEvent) {
        #[cfg(target_arch = "wasm32")]
        self.poll_page_start(_event_loop);
        if let Some(gfx) = &self.gfx {
            gfx.window.request_redraw();
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(gfx) = &mut self.gfx else { return };
        let response = gfx.egui_state.on_window_event(&gfx.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gfx.config.width = size.width;
                gfx.config.height = size.height;
                // Minimised: keep the old surface until the window has an area again.
                if size.width > 0 && size.height > 0 {
                    gfx.surface.configure(&gfx.gpu.device, &gfx.config);
                }
                gfx.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {
                if response.repaint {
                    gfx.window.request_redraw();
                }
            }
        }
    }
}
