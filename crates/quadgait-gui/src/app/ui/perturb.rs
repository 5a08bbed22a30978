//! Disturbing the robot from the panels: the push buttons (an impulse along the robot's own
//! axes), pulling a part with the mouse (Ctrl+drag or right-drag in the 3D view, a spring from the
//! grabbed point to the pointer, as MuJoCo's viewer and rapier's testbed do), and the arrows that
//! show each outside force where it acts, scaled, with its value.

use egui::{Color32, Pos2, RichText, Stroke};
use glam::{DVec3, Vec2, Vec3};

use super::{Action, UiState};
use crate::app::worker::{Ray, SimCommand};
use quadgait_core::sim::{Push, Snapshot};
use quadgait_run::style::FORCE_RGB;

/// Arrow length per newton in the 3D view, metres: the robot's weight (≈ 10 N) is as long as
/// the robot.
pub const ARROW_M_PER_N: f32 = 0.025;

/// Longest arrow drawn, metres.
const MAX_ARROW_M: f32 = 0.4;

/// Push impulses on offer, N·s: from a nudge to what tips the 1 kg robot.
pub const PUSH_IMPULSE_RANGE_NS: std::ops::RangeInclusive<f64> = 0.02..=3.0;

/// The robot's forward and left axes on the floor, from the body's pose in `snapshot`.
fn robot_axes(snapshot: Option<&Snapshot>) -> (DVec3, DVec3) {
    let forward = snapshot
        .and_then(Snapshot::body_pose)
        .map(|pose| pose.transform_vector3(Vec3::X))
        .map(|f| Vec3::new(f.x, f.y, 0.0).normalize_or(Vec3::X))
        .unwrap_or(Vec3::X)
        .as_dvec3();
    (forward, DVec3::Z.cross(forward))
}

impl UiState {
    /// The push buttons and the hint for pulling.
    pub(super) fn push_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Push");
        ui.add(
            egui::Slider::new(&mut self.push_impulse_ns, PUSH_IMPULSE_RANGE_NS)
                .logarithmic(true)
                .text("impulse (N·s)"),
        )
        .on_hover_text(format!(
            "delivered over {:.1} s on the body's centre of mass; the robot weighs about 1 kg, \
             so 0.3 N·s is a 0.3 m/s kick",
            Push::DEFAULT_DURATION_S
        ));
        let (forward, left) = robot_axes(self.snapshot.as_ref());
        ui.horizontal_wrapped(|ui| {
            for (name, dir) in [
                ("forward", forward),
                ("back", -forward),
                ("left", left),
                ("right", -left),
                ("up", DVec3::Z),
            ] {
                if ui.button(name).clicked() {
                    let impulse = dir * self.push_impulse_ns;
                    actions.push(Action::Sim(SimCommand::Push(Push::from_impulse(
                        0.0,
                        impulse,
                        Push::DEFAULT_DURATION_S,
                    ))));
                }
            }
        });
        ui.label(RichText::new("Ctrl+drag or right-drag on the robot: pull it").weak());
    }

    /// Starts, moves or ends a pull from the 3D view's pointer; returns whether the pointer is
    /// pulling (so it does not also orbit the camera).
    pub(super) fn pull(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        rect: egui::Rect,
        actions: &mut Vec<Action>,
    ) -> bool {
        let ray = |pos: Pos2| {
            let ndc = Vec2::new(
                (pos.x - rect.left()) / rect.width() * 2.0 - 1.0,
                1.0 - (pos.y - rect.top()) / rect.height() * 2.0,
            );
            let (origin, dir) = self.camera.ray_through(ndc, rect.aspect_ratio());
            Ray {
                origin_m: origin.as_dvec3(),
                direction: dir.as_dvec3(),
            }
        };
        let pointer = response.interact_pointer_pos();
        let ctrl = ui.input(|i| i.modifiers.command || i.modifiers.ctrl);
        let secondary = response.dragged_by(egui::PointerButton::Secondary);
        if response.drag_started() && (ctrl || secondary) {
            if let Some(p) = pointer {
                actions.push(Action::Sim(SimCommand::Grab(ray(p))));
                self.pulling = true;
            }
        } else if self.pulling && response.drag_stopped() {
            actions.push(Action::Sim(SimCommand::Release));
            self.pulling = false;
        } else if self.pulling
            && response.dragged()
            && let Some(p) = pointer
        {
            actions.push(Action::Sim(SimCommand::DragTo(ray(p))));
        }
        self.pulling
    }
}

/// Draws each outside force in `snapshot` as an arrow in the 3D view's `rect` (and, for a pull,
/// a thin line to the pointer's target), labelled with its magnitude.
pub(super) fn draw_force_arrows(
    painter: &egui::Painter,
    rect: egui::Rect,
    view_proj: glam::Mat4,
    snapshot: &Snapshot,
) {
    let to_screen = |p: Vec3| {
        let ndc = view_proj.project_point3(p);
        (ndc.z > 0.0 && ndc.z < 1.0).then(|| {
            Pos2::new(
                rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
            )
        })
    };
    let [r, g, b] = FORCE_RGB;
    let colour = Color32::from_rgb(r, g, b);
    for f in &snapshot.applied_forces {
        let length = (f.force_n.length() * ARROW_M_PER_N).min(MAX_ARROW_M);
        let tip = f.at_m + f.force_n.normalize_or_zero() * length;
        if let Some(target) = f.target_m
            && let (Some(a), Some(b)) = (to_screen(f.at_m), to_screen(target))
        {
            painter.line_segment([a, b], Stroke::new(1.0, colour.gamma_multiply(0.6)));
            painter.circle_stroke(b, 4.0, Stroke::new(1.5, colour));
        }
        let (Some(a), Some(b)) = (to_screen(f.at_m), to_screen(tip)) else {
            continue;
        };
        painter.arrow(a, b - a, Stroke::new(3.0, colour));
        painter.text(
            b + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            format!("{:.2} N", f.force_n.length()),
            egui::FontId::proportional(15.0),
            colour,
        );
    }
}
