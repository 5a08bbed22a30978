//! What MuJoCo's `simulate` shows beside the robot, for this robot: its toes' contact points and
//! normal-force arrows, the centre of mass with its floor projection inside the support polygon
//! (the rule's premise made visible: the body tips onto a swing toe when the projection leaves
//! the polygon of the stance toes), and a live joint table (angle, target, torque).

use egui::{Color32, Pos2, RichText, Stroke};
use glam::Vec3;

use super::{LEG_COLOURS, UiState};
use quadgait_core::model::Leg;
use quadgait_core::sim::Snapshot;

/// Length of a toe's force arrow per newton, metres: a toe carrying the robot's whole weight
/// (9.8 N) draws a 10 cm arrow, about the body's width.
pub const CONTACT_ARROW_M_PER_N: f32 = 0.01;

/// What the 3D view draws over the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Overlays {
    /// Each stance toe's contact point and its normal force as an arrow.
    pub contacts: bool,
    /// The centre of mass, its floor projection and the support polygon.
    pub centre_of_mass: bool,
    /// The joint table under the controls.
    pub joints: bool,
}

/// World → view pixels, `None` behind the camera.
fn projector(rect: egui::Rect, view_proj: glam::Mat4) -> impl Fn(Vec3) -> Option<Pos2> {
    move |p: Vec3| {
        let ndc = view_proj.project_point3(p);
        (ndc.z > 0.0 && ndc.z < 1.0).then(|| {
            Pos2::new(
                rect.left() + (ndc.x + 1.0) * 0.5 * rect.width(),
                rect.top() + (1.0 - ndc.y) * 0.5 * rect.height(),
            )
        })
    }
}

/// The toes in stance (force above `threshold_n`), in the order that walks the support polygon
/// round: LF, RF, RH, LH.
pub fn support_polygon(s: &Snapshot, threshold_n: f64) -> Vec<Vec3> {
    [Leg::LF, Leg::RF, Leg::RH, Leg::LH]
        .into_iter()
        .filter(|l| s.normal_forces_n[l.index()] > threshold_n)
        .map(|l| {
            let p = s.toe_bottoms_m[l.index()];
            Vec3::new(p.x, p.y, 0.0)
        })
        .collect()
}

/// Whether the floor point `p` lies inside the convex polygon `poly` (its vertices in order;
/// fewer than three: never).
pub fn inside(poly: &[Vec3], p: Vec3) -> bool {
    if poly.len() < 3 {
        return false;
    }
    let side = |a: Vec3, b: Vec3| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    let sides: Vec<f32> = (0..poly.len())
        .map(|i| side(poly[i], poly[(i + 1) % poly.len()]))
        .collect();
    sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0)
}

impl UiState {
    /// The overlays switched on, over the 3D view `rect`.
    pub(super) fn draw_overlays(&self, painter: &egui::Painter, rect: egui::Rect) {
        let Some(s) = &self.snapshot else { return };
        let to_screen = projector(rect, self.camera.view_proj(rect.aspect_ratio()));
        if self.overlays.contacts {
            for leg in Leg::ALL {
                let n = s.normal_forces_n[leg.index()];
                if n <= self.contact_threshold_n {
                    continue;
                }
                let at = s.toe_bottoms_m[leg.index()];
                let tip = at + Vec3::Z * (n as f32 * CONTACT_ARROW_M_PER_N);
                let colour = LEG_COLOURS[leg.index()];
                if let (Some(a), Some(b)) = (to_screen(at), to_screen(tip)) {
                    painter.circle_filled(a, 3.5, colour);
                    painter.arrow(a, b - a, Stroke::new(2.0, colour));
                    painter.text(
                        b,
                        egui::Align2::LEFT_BOTTOM,
                        format!("{n:.1} N"),
                        egui::FontId::proportional(12.0),
                        colour,
                    );
                }
            }
        }
        if self.overlays.centre_of_mass {
            self.draw_centre_of_mass(painter, s, &to_screen);
        }
    }

    fn draw_centre_of_mass(
        &self,
        painter: &egui::Painter,
        s: &Snapshot,
        to_screen: &impl Fn(Vec3) -> Option<Pos2>,
    ) {
        let poly = support_polygon(s, self.contact_threshold_n);
        let com = s.centre_of_mass_m;
        let ground = Vec3::new(com.x, com.y, 0.0);
        let supported = inside(&poly, ground);
        let colour = if supported {
            Color32::from_rgb(30, 30, 30)
        } else {
            Color32::from_rgb(214, 39, 40)
        };
        let pts: Vec<Pos2> = poly.iter().filter_map(|&p| to_screen(p)).collect();
        if pts.len() >= 2 {
            let mut ring = pts.clone();
            ring.push(pts[0]);
            painter.line(ring, Stroke::new(2.0, Color32::from_rgb(30, 30, 30)));
        }
        if let (Some(c), Some(g)) = (to_screen(com), to_screen(ground)) {
            painter.line_segment([c, g], Stroke::new(1.0, colour));
            painter.circle_filled(c, 5.0, colour);
            painter.circle_stroke(g, 5.0, Stroke::new(2.0, colour));
            let what = if supported {
                "centre of mass over the support polygon"
            } else {
                "centre of mass outside the support polygon: tipping"
            };
            painter.text(
                g + egui::vec2(8.0, 8.0),
                egui::Align2::LEFT_TOP,
                what,
                egui::FontId::proportional(12.0),
                colour,
            );
        }
    }

    /// The overlay switches.
    pub(super) fn overlay_controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.overlays.contacts, "contacts")
                .on_hover_text("each stance toe's contact point and normal force (1 cm per N)");
            ui.checkbox(&mut self.overlays.centre_of_mass, "centre of mass")
                .on_hover_text(
                    "the centre of mass, its floor projection and the polygon of the stance \
                     toes: red when the projection leaves it (the body tips)",
                );
            ui.checkbox(&mut self.overlays.joints, "joints")
                .on_hover_text("each joint's angle, the rule's target and the servo torque");
        });
        if self.overlays.joints {
            self.joint_table(ui);
        }
    }

    /// Angle, target and torque of the eight joints, live.
    fn joint_table(&self, ui: &mut egui::Ui) {
        let Some(s) = &self.snapshot else { return };
        egui::Grid::new("joints").striped(true).show(ui, |ui| {
            for h in ["joint", "angle °", "target °", "torque N·m"] {
                ui.label(RichText::new(h).small().strong());
            }
            ui.end_row();
            for leg in Leg::ALL {
                let i = leg.index();
                let (a, t) = (s.joint_angles[i], s.joint_targets[i]);
                for (j, (name, angle, target)) in [
                    ("hip", a.hip_rad, t.hip_rad),
                    ("knee", a.knee_rad, t.knee_rad),
                ]
                .into_iter()
                .enumerate()
                {
                    let label = format!("{} {name}", leg.label());
                    ui.label(RichText::new(label).small().color(LEG_COLOURS[i]));
                    for v in [
                        angle.to_degrees(),
                        target.to_degrees(),
                        s.joint_torques_nm[i][j],
                    ] {
                        ui.label(RichText::new(format!("{v:7.2}")).small().monospace());
                    }
                    ui.end_row();
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_is_inside_a_square_and_outside_a_segment() {
        let sq = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        assert!(inside(&sq, Vec3::new(0.5, 0.5, 0.0)));
        assert!(!inside(&sq, Vec3::new(1.5, 0.5, 0.0)));
        assert!(!inside(&sq[..2], Vec3::new(0.5, 0.0, 0.0)));
    }
}
