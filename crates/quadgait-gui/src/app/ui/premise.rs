//! The panel's line on the rule's premise: the worst swing load of the run so far. The paper's
//! rule assumes a swinging toe is in the air and reads 0 N ([`quadgait_core::analysis::premise`]); the
//! line turns the caution colour when a swing carries load, and the footfall diagram marks
//! each touching swing.

use egui::{Color32, RichText};

use super::UiState;
use quadgait_core::analysis::premise::UNLOADED_SWING_MAX_N;
use quadgait_core::model::Leg;
use quadgait_run::style::CAUTION_RGB;

impl UiState {
    /// "swing load: worst RF 1.41 N; LH touches in 92 % of its swing", in the caution colour
    /// unless every swing is unloaded. Nothing before the first samples.
    pub(super) fn premise_line(&self, ui: &mut egui::Ui) {
        // Mass and speed do not enter the swing figures; the cost of transport is not shown here.
        let duty = quadgait_core::analysis::premise::Duty {
            contact: [0.0; 4],
            phase: [0.0; 4],
        };
        let p = self.premise.summary(duty, 0.0, 0.0);
        if self.history.t_s.len() < 2 {
            return;
        }
        let worst = |v: [f64; 4]| {
            Leg::ALL
                .into_iter()
                .max_by(|a, b| v[a.index()].total_cmp(&v[b.index()]))
                .unwrap_or(Leg::LF)
        };
        let (loaded, touching) = (worst(p.swing_force_n), worst(p.swing_touching));
        let text = format!(
            "swing load: worst {} {:.2} N; {} touches in {:.0} % of its swing",
            loaded.label(),
            p.swing_force_n[loaded.index()],
            touching.label(),
            p.swing_touching[touching.index()] * 100.0
        );
        let [r, g, b] = CAUTION_RGB;
        let colour = if p.swing_unloaded() {
            ui.visuals().text_color()
        } else {
            Color32::from_rgb(r, g, b)
        };
        ui.label(RichText::new(text).color(colour))
            .on_hover_text(format!(
                "The rule assumes a swinging toe is in the air (0 N). Unloaded: every swing \
             averages <= {UNLOADED_SWING_MAX_N} N and touches in <= 10 % of its samples. \
             The footfall diagram marks touching swings."
            ));
    }
}
