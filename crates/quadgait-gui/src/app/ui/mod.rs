//! The app's panels, in egui and nothing else (no winit, no wgpu): the parameter sliders, the
//! live plots of phase differences, toe forces and footfalls, the gait badge and the status line.
//! [`UiState::show`] draws a frame and returns the [`Action`]s the user asked for; the app (or a
//! headless capture, or a test) decides what they do. The 3D view is an underlay: the scene's
//! texture, drawn under the panels by the compositor (`underlay`).

pub mod compose;
pub mod envelope;
pub mod inspect;
mod perturb;
mod playback;
mod plots;
mod premise;
pub mod presets;
mod raster;
mod rule;
mod status;
pub mod underlay;

pub use perturb::{ARROW_M_PER_N, PUSH_IMPULSE_RANGE_NS};

pub use plots::{History, LEG_COLOURS, MAX_HISTORY, SPANS_S, half_pi_label, label_slots};

use egui::{Color32, RichText};

use crate::app::worker::{SimCommand, Speed, Status, Telemetry};
use crate::render::{Camera, CameraPreset};
use quadgait_core::analysis::CurrentGait;
use quadgait_core::analysis::Cycle;
use quadgait_core::analysis::premise::PremiseStats;
use quadgait_core::controller::GaitParams;
use quadgait_core::sim::Snapshot;
use quadgait_run::run::script::RunEvent;

/// Adds the shipped DejaVu Sans as the fallback of egui's fonts: the panels write θ′, σ′, ω0,
/// ¾ and →, which egui's own fonts lack. Call once per context.
pub fn install_fonts(ctx: &egui::Context) {
    ctx.add_font(egui::epaint::text::FontInsert {
        name: "DejaVuSans".into(),
        data: egui::FontData::from_static(quadgait_run::style::DEJAVU_SANS),
        families: [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
            .into_iter()
            .map(|family| egui::epaint::text::InsertFontFamily {
                family,
                priority: egui::epaint::text::FontPriority::Lowest,
            })
            .collect(),
    });
}

/// The height kept for the numerics caveat at the top of the controls, points: two lines of
/// small text.
pub const CAVEAT_BANNER_HEIGHT: f32 = 30.0;

/// How long a notice (a file written, a robot loaded) stays on screen, seconds.
pub const NOTICE_S: f64 = 8.0;

/// What the user asked for in one frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    /// What the panels ask of the running simulation, passed to the worker as it is.
    Sim(SimCommand),
    /// Save the composited frame as PNG.
    Screenshot,
    /// Save the run so far as CSV.
    ExportCsv,
    /// Restart on a robot config (the robot and condition buttons).
    Restart(Restart),
    /// F11.
    ToggleFullscreen,
    /// Start or stop recording a clip of the window.
    ToggleRecord,
}

/// A new run from the robot and condition buttons.
#[derive(Clone, Debug, PartialEq)]
pub struct Restart {
    /// The robot config.
    pub robot: std::path::PathBuf,
    /// New parameters, or the sliders' current ones.
    pub params: Option<GaitParams>,
    /// Simulated seconds before the first frame (the gait already held).
    pub warm_start_s: f64,
}

/// Everything the panels show and edit.
pub struct UiState {
    /// Which gait rule runs: the rule's sliders are shown, the other's are not.
    pub rule: quadgait_core::model::config::ControllerKind,
    /// The Tegotae sliders' values (sent to the worker when they change).
    pub tegotae: quadgait_core::controller::tegotae::TegotaeParams,
    /// The Tegotae values last sent to the worker.
    tegotae_sent: quadgait_core::controller::tegotae::TegotaeParams,
    /// Shown on top of the panel when the robot's gaits are not converged
    /// ([`quadgait_core::model::RobotConfig::numerics_caveat`]).
    pub numerics_caveat: Option<String>,
    /// The sliders' values (sent to the worker when they change).
    pub params: GaitParams,
    /// The values last sent to the worker: a change is sent when the sliders differ from them
    /// and none is being dragged.
    params_sent: GaitParams,
    /// Paused (as the worker last said, or as just asked).
    pub paused: bool,
    /// Speed asked for.
    pub speed: Speed,
    /// The 3D camera.
    pub camera: Camera,
    /// Plot span (`None`: whole run).
    pub span_s: Option<f64>,
    /// The plots' data.
    pub history: History,
    /// The plots' data drawn as images, reused while nothing changed.
    plot_layers: plots::PlotLayers,
    /// This frame's pixels under egui's shapes (the 3D view, the plots' data), handed to the
    /// compositor with the frame.
    pub underlays: Vec<underlay::Underlay>,
    /// The latest snapshot.
    pub snapshot: Option<Snapshot>,
    /// The worker's status.
    pub status: Status,
    /// The current gait.
    pub gait: CurrentGait,
    /// Sim time / wall time.
    pub real_time_factor: f64,
    /// Steps per second of the worker.
    pub steps_per_s: f64,
    /// The app's frame time, ms (shown in the status line).
    pub frame_ms: f64,
    /// The last messages (exports, screenshots), each shown for [`NOTICE_S`].
    pub notices: Vec<String>,
    /// When each notice was first shown (egui's clock).
    notice_times: Vec<f64>,
    /// Drawn by `quadgait capture`, not a live window: the status bar says so instead of showing
    /// rates that do not exist there.
    pub offscreen: bool,
    /// The size in physical pixels the 3D view had in the last frame: the app renders the scene
    /// at this size.
    pub view_px: (u32, u32),
    /// The run's classified LF cycles: the gait band under the Δφ plot.
    pub cycles: Vec<Cycle>,
    /// What happened to the run (slider moves, pushes): the plots' marks.
    pub events: Vec<RunEvent>,
    /// The push buttons' impulse, N·s.
    pub push_impulse_ns: f64,
    /// A pull (Ctrl+drag) is under way.
    pub pulling: bool,
    /// The worker is fast-forwarding to a maintained gait.
    pub fast_forward: bool,
    /// The app is recording a clip.
    pub recording: bool,
    /// The panels' zoom factor.
    pub ui_scale: f32,
    run_id: u64,
    contact_threshold_n: f64,
    /// Whether the swings of this run have been in the air (the rule's premise), from every
    /// sample the panel was given.
    premise: PremiseStats,
    /// The 3D view's overlays and the joint table, as switched on.
    pub overlays: inspect::Overlays,
    /// The robot file typed into the picker's path field.
    pub robot_path: String,
    /// When the body lay tipped over, `(from, to)` s; the last is open while it still lies so.
    falls: status::Falls,
    /// The kept render snapshots and where the user scrubbed to.
    pub timeline: playback::Timeline,
    /// Each leg's unwrapped phase over the run (the web page's step count).
    pub phase_turns: playback::PhaseTurns,
}

impl UiState {
    /// Sliders preset to `params`.
    pub fn new(params: GaitParams, contact_threshold_n: f64) -> Self {
        let tegotae = quadgait_core::controller::tegotae::TegotaeParams::of(
            &quadgait_core::model::config::TegotaeConfig::DEFAULT,
        );
        UiState {
            params,
            params_sent: params,
            tegotae,
            tegotae_sent: tegotae,
            paused: false,
            speed: Speed::RealTime(1.0),
            camera: Camera::preset(CameraPreset::ThreeQuarter, glam::Vec3::ZERO),
            span_s: Some(20.0),
            history: History::default(),
            plot_layers: plots::PlotLayers::default(),
            underlays: Vec::new(),
            snapshot: None,
            status: Status::Running,
            gait: CurrentGait {
                gait: None,
                cycles: 0,
            },
            real_time_factor: 0.0,
            steps_per_s: 0.0,
            frame_ms: 0.0,
            notices: Vec::new(),
            notice_times: Vec::new(),
            offscreen: false,
            view_px: (640, 480),
            cycles: Vec::new(),
            events: Vec::new(),
            push_impulse_ns: 0.3,
            pulling: false,
            fast_forward: false,
            recording: false,
            ui_scale: 1.0,
            run_id: 0,
            contact_threshold_n,
            premise: PremiseStats::new(contact_threshold_n),
            numerics_caveat: None,
            falls: status::Falls::default(),
            timeline: playback::Timeline::default(),
            phase_turns: playback::PhaseTurns::default(),
            overlays: inspect::Overlays::default(),
            robot_path: String::new(),
            rule: quadgait_core::model::config::ControllerKind::Paper,
        }
    }

    /// The parameters the simulation now runs (a restart, a capture's schedule): the sliders
    /// show them and nothing is sent for them.
    pub fn set_params_applied(&mut self, params: GaitParams) {
        self.params = params;
        self.params_sent = params;
    }

    /// Takes the rule, its parameters and the caveat of the robot the simulation runs.
    pub fn set_robot(&mut self, config: &quadgait_core::model::RobotConfig) {
        self.rule = config.controller.kind;
        self.tegotae = quadgait_core::controller::tegotae::TegotaeParams::of(&config.tegotae);
        self.tegotae_sent = self.tegotae;
        self.numerics_caveat = config.numerics_caveat();
    }

    /// Takes in what the worker published.
    pub fn absorb(&mut self, t: Telemetry) {
        if t.run_id != self.run_id {
            self.history = History::default();
            self.premise = PremiseStats::new(self.contact_threshold_n);
            self.cycles.clear();
            self.events.clear();
            self.falls = status::Falls::default();
            self.timeline = playback::Timeline::default();
            self.phase_turns = playback::PhaseTurns::default();
            self.run_id = t.run_id;
        }
        self.cycles.extend(t.cycles);
        self.events.extend(t.events);
        self.fast_forward = t.fast_forward;
        self.history.extend(&t.samples, self.contact_threshold_n);
        t.samples.iter().for_each(|s| self.premise.push(s));
        self.falls.extend(&t.samples);
        self.phase_turns.extend(&t.samples);
        self.timeline.extend(t.keyframes);
        if self.timeline.scrubbing() {
            self.timeline.latest = Some(t.snapshot);
        } else {
            self.camera.track(t.snapshot.body_position_m);
            self.snapshot = Some(t.snapshot);
        }
        self.paused = matches!(t.status, Status::Paused);
        self.status = t.status;
        self.speed = t.speed;
        self.gait = t.gait;
        self.real_time_factor = t.real_time_factor;
        self.steps_per_s = t.steps_per_s;
        self.notices.extend(t.notices);
    }

    /// Draws one frame of the panels around a central 3D view, which `with_scene` asks the
    /// compositor to fill with the scene (rendered at [`UiState::view_px`]). Returns what the
    /// user did.
    pub fn show(&mut self, ui: &mut egui::Ui, with_scene: bool) -> Vec<Action> {
        let mut actions = Vec::new();
        self.underlays.clear();
        if ui.ctx().zoom_factor() != self.ui_scale {
            ui.ctx().set_zoom_factor(self.ui_scale);
        }
        self.shortcuts(ui.ctx(), &mut actions);
        // The panels paint no fill of their own: the frame is cleared to their colour
        // (`compose::EguiFrame::background`), which on a software rasteriser saves filling
        // two thirds of the window's pixels a second time every frame.
        let panel = egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT);
        egui::Panel::top("status").frame(panel).show(ui, |ui| {
            ui.horizontal(|ui| {
                self.status_bar(ui);
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    self.file_controls(ui, &mut actions)
                });
            });
        });
        egui::Panel::right("controls")
            .frame(panel)
            .resizable(false)
            .exact_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui, &mut actions))
            });
        egui::Panel::bottom("plots")
            .frame(panel)
            .resizable(true)
            .default_size(330.0)
            .min_size(200.0)
            .show(ui, |ui| self.plots(ui));
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| self.view(ui, with_scene, &mut actions));
        actions
    }

    fn controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        self.caveat_banner(ui);
        self.gait_heading(ui);
        self.premise_line(ui);
        ui.separator();
        self.rule_controls(ui, actions);
        ui.separator();
        self.simulation_controls(ui, actions);
        ui.separator();
        self.push_controls(ui, actions);
        ui.separator();
        self.view_controls(ui, actions);
    }

    /// The robot's numerics caveat, in a space of its own that is kept when there is none, so
    /// loading another robot moves no button.
    fn caveat_banner(&self, ui: &mut egui::Ui) {
        let size = egui::vec2(ui.available_width(), CAVEAT_BANNER_HEIGHT);
        ui.allocate_ui_with_layout(size, egui::Layout::top_down(egui::Align::Min), |ui| {
            ui.set_min_size(size);
            ui.set_max_size(size);
            if let Some(caveat) = &self.numerics_caveat {
                let [r, g, b] = quadgait_run::style::CAUTION_RGB;
                ui.label(
                    RichText::new(caveat)
                        .small()
                        .color(Color32::from_rgb(r, g, b)),
                );
            }
        });
    }

    /// The camera, the UI scale and fullscreen.
    fn view_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("View").on_hover_text(
            "drag: orbit · scroll: zoom · Ctrl+drag: pull\n\
             Space pause/resume · → step · Backspace reset · F11 fullscreen",
        );
        ui.checkbox(&mut self.camera.follow, "camera follows the robot");
        self.overlay_controls(ui);
        ui.horizontal_wrapped(|ui| {
            for (name, p) in [
                ("side", CameraPreset::Side),
                ("front", CameraPreset::Front),
                ("top", CameraPreset::Top),
                ("¾", CameraPreset::ThreeQuarter),
            ] {
                if ui.button(name).clicked() {
                    let follow = self.camera.follow;
                    self.camera = Camera::preset(p, self.camera.target_m);
                    self.camera.follow = follow;
                }
            }
        });

        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut self.ui_scale, 0.75..=2.0).text("UI scale"));
            if ui
                .button("fullscreen")
                .on_hover_text("fullscreen (F11)")
                .clicked()
            {
                actions.push(Action::ToggleFullscreen);
            }
        });
    }

    /// Screenshot, CSV export and recording, right to left at the end of the status bar.
    fn file_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let record = if self.recording {
            "■ stop recording"
        } else {
            "● record"
        };
        if ui
            .button(record)
            .on_hover_text("write the window as an animated GIF (it plays at the speed watched)")
            .clicked()
        {
            actions.push(Action::ToggleRecord);
        }
        if ui.button("export CSV").clicked() {
            actions.push(Action::ExportCsv);
        }
        if ui.button("screenshot").clicked() {
            actions.push(Action::Screenshot);
        }
    }

    /// The latest notices (a file written, a robot loaded), each for [`NOTICE_S`], over the
    /// bottom of the 3D view so they move nothing.
    fn draw_notices(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        let now = ui.input(|i| i.time);
        self.notice_times.resize(self.notices.len(), now);
        let recent: Vec<&String> = self
            .notices
            .iter()
            .zip(&self.notice_times)
            .rev()
            .filter(|(_, t)| now - **t < NOTICE_S)
            .map(|(n, _)| n)
            .take(3)
            .collect();
        for (k, n) in recent.iter().enumerate() {
            let at = rect.left_bottom() + egui::vec2(8.0, -8.0 - 16.0 * k as f32);
            ui.painter().text(
                at,
                egui::Align2::LEFT_BOTTOM,
                n.as_str(),
                egui::FontId::proportional(13.0),
                Color32::from_rgb(20, 20, 20),
            );
        }
        if !recent.is_empty() {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_secs(1));
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, with_scene: bool, actions: &mut Vec<Action>) {
        let rect = ui.available_rect_before_wrap();
        let ppp = ui.ctx().pixels_per_point();
        self.view_px = (
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        );
        let response = ui.allocate_rect(rect, egui::Sense::drag());
        if with_scene {
            self.underlays.push(underlay::Underlay {
                rect_px: underlay::RectPx::from_points(rect, ppp),
                source: underlay::UnderlaySource::Scene,
            });
        }
        if let Some(snapshot) = &self.snapshot {
            let view_proj = self.camera.view_proj(rect.aspect_ratio());
            perturb::draw_force_arrows(ui.painter(), rect, view_proj, snapshot);
        }
        self.draw_overlays(ui.painter(), rect);
        self.draw_notices(ui, rect);
        if self.pull(ui, &response, rect, actions) {
            return;
        }
        if response.dragged() {
            let d = response.drag_delta();
            self.camera.orbit(-d.x * 0.4, d.y * 0.3);
        }
        if response.hovered() {
            let scroll = ui.ctx().input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom((-scroll * 0.002).exp());
            }
        }
    }
}
