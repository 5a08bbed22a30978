//! The app as a demonstration instrument (issue 29): what a glance at the window must tell — the
//! gait band's legend, the fell state, the π/2 phase axis, the reserved caveat space — a slider
//! drag that is one change, and condition buttons whose tooltips say what the robots measurably
//! do.

use std::sync::atomic::AtomicBool;

use crate::app::{harness, wait_for, worker};
use quadgait::analysis::Gait;
use quadgait::app::ui::presets::{MEASURED, MEASURED_FOR_S};
use quadgait::app::ui::{Action, half_pi_label, label_slots};
use quadgait::app::worker::{SimCommand, Speed};
use quadgait::model::Robot;
use quadgait::run::experiment::run_condition;

use egui_kittest::kittest::{Queryable, by};

#[test]
fn the_gait_band_has_a_legend_of_every_colour_it_can_show() {
    let mut h = harness();
    h.run();
    for gait in Gait::ALL {
        let name = quadgait::style::gait_label(gait);
        assert!(
            h.query_all_by_label(&name).count() >= 1,
            "no legend entry for {name}"
        );
    }
    for name in ["no gait", "fell"] {
        assert_eq!(h.query_all_by_label(name).count(), 1, "{name}");
    }
}

#[test]
fn a_robot_on_its_side_reads_fell_in_the_gait_label_and_the_status_bar() {
    let (w, rx) = worker(false, Speed::Max);
    let mut t = wait_for(&w, &rx, |t| !t.samples.is_empty());
    let mut h = harness();
    h.run();
    assert_eq!(
        h.query_all_by_label("fell").count(),
        1,
        "only the legend says fell"
    );
    let mut tipped = t.samples.last().copied().expect("a sample");
    tipped.body_up_z = 0.0;
    t.samples = vec![tipped];
    h.state_mut().ui.absorb(t);
    h.run();
    assert!(h.state().ui.fallen());
    assert_eq!(
        h.query_all_by_label("fell").count(),
        2,
        "the gait label says fell"
    );
    let _status = h.get_by_label("fell: the body is tipped over — Backspace resets");
}

#[test]
fn the_phase_axis_is_marked_in_half_pi() {
    let pi = std::f64::consts::PI;
    let labels: Vec<String> = (0..=4)
        .map(|k| half_pi_label(k as f64 * pi / 2.0))
        .collect();
    assert_eq!(labels, ["0", "π/2", "π", "3π/2", "2π"]);
}

#[test]
fn event_labels_that_would_overlap_are_left_out() {
    // Six marks of a slider drag 5 px apart, labels 60 px wide: only the first prints, then the
    // next that clears it.
    let xs = [100.0, 105.0, 110.0, 115.0, 120.0, 200.0];
    let shown = label_slots(&xs, &[60.0; 6], 4.0);
    assert_eq!(shown, [true, false, false, false, false, true]);
}

#[test]
fn the_caveat_has_its_space_so_loading_a_robot_moves_no_button() {
    let mut h = harness();
    h.run();
    let before = h.get_by_label("pause").rect();
    let one_iteration =
        Robot::load(&quadgait::model::RobotConfig::one_iteration_path()).expect("variant loads");
    h.state_mut().ui.set_robot(&one_iteration.config);
    h.run();
    let caveat = one_iteration.config.numerics_caveat().expect("flagged");
    let _shown = h.get_by_label(&caveat);
    assert_eq!(
        h.get_by_label("pause").rect(),
        before,
        "the pause button moved"
    );
}

#[test]
fn a_slider_drag_is_one_change_sent_at_release() {
    let mut h = harness();
    h.run();
    let rect = h
        .get(
            by().role(egui::accesskit::Role::Slider)
                .label_contains("θ′"),
        )
        .rect();
    let y = rect.center().y;
    h.hover_at(egui::pos2(rect.left() + 10.0, y));
    h.run();
    h.drag_at(egui::pos2(rect.left() + 10.0, y));
    h.run();
    let sends = |h: &egui_kittest::Harness<'static, crate::app::Panels>| {
        h.state()
            .actions
            .iter()
            .filter(|a| matches!(a, Action::Sim(SimCommand::SetParams(_))))
            .count()
    };
    for k in 1..=6 {
        h.hover_at(egui::pos2(rect.left() + 10.0 + 12.0 * k as f32, y));
        h.run();
    }
    assert_eq!(sends(&h), 0, "nothing is sent while the slider is dragged");
    let moved = h.state().ui.params.theta_deg;
    assert!((moved - 0.99).abs() > 0.05, "the drag moved θ′: {moved}");
    h.drop_at(egui::pos2(rect.left() + 82.0, y));
    h.run();
    h.run();
    assert_eq!(
        sends(&h),
        1,
        "one change at release: {:?}",
        h.state().actions
    );
}

#[test]
fn each_condition_buttons_tooltip_is_what_the_robot_measurably_does() {
    let stop = AtomicBool::new(false);
    for m in MEASURED {
        let robot = Robot::load(&(m.robot)()).expect("robot");
        let params = quadgait::controller::GaitParams {
            theta_deg: m.theta_deg,
            ..quadgait::controller::GaitParams::PAPER_WALK
        };
        let r = run_condition(&robot, params, MEASURED_FOR_S, &stop, |_| Ok(())).expect("runs");
        let first = r.analyzer.maintained().into_iter().next();
        match (m.gait, first) {
            (None, None) => {}
            (Some(g), Some(e)) => {
                assert_eq!(e.gait, g, "{}", m.sentence());
                assert!(
                    (e.start_s - m.from_s).abs() < 1.0,
                    "{}: first maintained from {:.1} s",
                    m.sentence(),
                    e.start_s
                );
            }
            (claim, got) => panic!("{}: claims {claim:?}, measured {got:?}", m.sentence()),
        }
    }
}
