//! The gait classifier on synthetic phase series of every gait: the ideal pattern with noise is
//! recognised cycle by cycle, held episodes are "maintained" after more than five cycles, and a
//! pattern between gaits is `none`.

use std::f64::consts::TAU;

use glam::{DVec2, DVec3};
use quadgait::analysis::{
    DEFAULT_TOLERANCE_RAD, Gait, GaitAnalyzer, MAINTAINED_MIN_CYCLES, classify, episodes,
    phase_differences,
};
use quadgait::controller::Phase;
use quadgait::sim::StepSample;

/// A deterministic pseudo-random jitter in [-1, 1].
fn jitter(i: u64) -> f64 {
    let x = (i
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407)
        >> 33) as f64;
    x / (u32::MAX as f64 / 2.0) - 1.0
}

/// Samples of a gait: each leg lags LF by the ideal fraction, plus `noise_rad` of jitter.
fn synthetic(gait: Gait, cycles: usize, period_s: f64, noise_rad: f64) -> Vec<StepSample> {
    let lags = gait.ideal_lag_cycles();
    let dt = 0.01;
    let n = (cycles as f64 * period_s / dt) as u64;
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let lf = 1.5 * std::f64::consts::PI + TAU * t / period_s;
            let mut phases = [Phase::wrap(lf); 4];
            for (j, lag) in lags.iter().enumerate() {
                phases[j + 1] = Phase::wrap(lf - lag * TAU + noise_rad * jitter(i * 3 + j as u64));
            }
            StepSample {
                t_s: t,
                phases,
                normal_forces_n: [2.5; 4],
                body_position_m: DVec3::new(0.03 * t, 0.0, 0.12),
                body_up_z: 1.0,
                body_heading_xy: DVec2::X,
                external_force_n: DVec3::ZERO,
                legs: None,
            }
        })
        .collect()
}

#[test]
fn ideal_patterns_classify_as_themselves() {
    for g in Gait::ALL {
        let dphi = g.ideal_lag_cycles().map(|c| c * TAU);
        assert_eq!(classify(dphi, DEFAULT_TOLERANCE_RAD), Some(g), "{g:?}");
        // Just inside and just outside the tolerance on one leg.
        let mut near = dphi;
        near[0] += DEFAULT_TOLERANCE_RAD * 0.95;
        assert_eq!(classify(near, DEFAULT_TOLERANCE_RAD), Some(g));
        let mut off = dphi;
        off[0] += DEFAULT_TOLERANCE_RAD * 1.05;
        assert_eq!(classify(off, DEFAULT_TOLERANCE_RAD), None, "{g:?} off");
    }
}

#[test]
fn between_gaits_is_none() {
    // Halfway between walk (0.75, 0.5, 0.25) and trot (0.5, 0.5, 0).
    let dphi = [0.625 * TAU, 0.5 * TAU, 0.125 * TAU];
    assert_eq!(classify(dphi, DEFAULT_TOLERANCE_RAD), None);
}

#[test]
fn phase_difference_sign_is_lag_behind_lf() {
    // RH a quarter cycle behind LF: Δφ_RH = +π/2 (walk's RH entry is 0.25).
    let lf = 1.0;
    let phases = [
        Phase::wrap(lf),
        Phase::wrap(lf - 0.75 * TAU),
        Phase::wrap(lf - 0.5 * TAU),
        Phase::wrap(lf - 0.25 * TAU),
    ];
    let d = phase_differences(phases);
    for (got, want) in d.iter().zip([0.75 * TAU, 0.5 * TAU, 0.25 * TAU]) {
        assert!((got - want).abs() < 1e-9, "{d:?}");
    }
}

#[test]
fn every_gait_series_is_maintained_cycle_by_cycle() {
    for g in Gait::ALL {
        let mut a = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, 0.05);
        for s in synthetic(g, 12, 1.6, 0.2) {
            a.push(&s);
        }
        let cycles = a.cycles();
        assert!(cycles.len() >= 10, "{g:?}: {} cycles", cycles.len());
        assert!(
            cycles.iter().all(|c| c.gait == Some(g)),
            "{g:?}: {cycles:?}"
        );
        let m = a.maintained();
        assert_eq!(m.len(), 1, "{g:?}: {m:?}");
        assert_eq!(m[0].gait, g);
        assert_eq!(m[0].cycles, cycles.len());
        assert!((a.mean_speed_m_s() - 0.03).abs() < 1e-6);
    }
}

#[test]
fn five_cycles_are_not_maintained_six_are() {
    // Walk for 5 or 6 LF cycles, then a pattern that matches nothing.
    for (walk_cycles, maintained) in [(5usize, false), (6, true)] {
        // LF starts at 3π/2, so its cycles run from 0.25 s to 1.25 s, … (1 s period).
        let break_at_s = 0.25 + walk_cycles as f64;
        let mut samples = synthetic(Gait::Walk, walk_cycles + 8, 1.0, 0.0);
        for s in samples.iter_mut().filter(|s| s.t_s >= break_at_s - 1e-9) {
            // RF in phase with LF, RH 0.4 cycle behind: no gait.
            s.phases[2] = s.phases[0];
            s.phases[3] = Phase::wrap(s.phases[0].rad() - 0.4 * TAU);
        }
        let mut a = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, 0.05);
        for s in &samples {
            a.push(s);
        }
        let walk = episodes(a.cycles())
            .into_iter()
            .find(|e| e.gait == Gait::Walk)
            .expect("a walk episode");
        assert_eq!(walk.cycles, walk_cycles, "{walk:?}");
        assert_eq!(walk.cycles >= MAINTAINED_MIN_CYCLES, maintained, "{walk:?}");
        assert_eq!(walk.maintained(), maintained);
    }
}
