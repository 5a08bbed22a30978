//! Ensembles of seeded starts (issue 20, item 5): each condition's probability of each gait,
//! with a 95 % Wilson interval, from members that differ only in a tiny start perturbation.

use std::collections::BTreeMap;

use quadgait::analysis::Gait;
use quadgait::run::ensemble::{Proportion, SEED_KEY, ensembles};
use quadgait::run::sweep::{GaitStats, SweepRow};

use crate::common::{assert_clean_failure, small_sweep};

fn close(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() < 1e-4 && (a.1 - b.1).abs() < 1e-4
}

#[test]
fn the_wilson_interval_matches_its_formula_and_stays_inside_zero_one() {
    let p = |successes, trials| Proportion { successes, trials };
    // n = 5: k = 3 -> [0.2307, 0.8824]; k = 0 -> [0, 0.4345]; k = 5 -> [0.5655, 1].
    assert!(
        close(p(3, 5).wilson_95(), (0.2307, 0.8824)),
        "{:?}",
        p(3, 5).wilson_95()
    );
    assert!(
        close(p(0, 5).wilson_95(), (0.0, 0.4345)),
        "{:?}",
        p(0, 5).wilson_95()
    );
    assert!(
        close(p(5, 5).wilson_95(), (0.5655, 1.0)),
        "{:?}",
        p(5, 5).wilson_95()
    );
    // More members, a narrower interval around the same p.
    let (lo, hi) = p(60, 100).wilson_95();
    assert!(lo > 0.5 && hi < 0.7, "{lo} {hi}");
    assert_eq!(p(0, 0).wilson_95(), (0.0, 1.0), "no members: nothing known");
}

fn member(theta_deg: f64, seed: f64, walk_s: Option<f64>) -> SweepRow {
    let episodes: BTreeMap<Gait, GaitStats> = walk_s
        .map(|s| {
            let stats = GaitStats {
                first_s: 10.0,
                longest_s: s,
                longest_cycles: (s / 2.0) as usize,
            };
            (Gait::Walk, stats)
        })
        .into_iter()
        .collect();
    SweepRow {
        theta_deg,
        params: vec![(SEED_KEY.to_owned(), seed)],
        omega0_deg_s: theta_deg / 0.02,
        gaits: episodes.keys().copied().collect(),
        episodes,
        mean_speed_m_s: 0.02,
        fell: false,
        body_measured: true,
        lf_cycles: 100,
        cycle_fraction: [0.0; 6],
        premise: None,
    }
}

#[test]
fn members_are_grouped_into_their_condition_with_the_odds_of_each_gait() {
    let walks = [Some(100.0), None, Some(1000.0), Some(300.0), None];
    let mut rows: Vec<SweepRow> = walks
        .iter()
        .enumerate()
        .map(|(k, w)| member(0.6, k as f64, *w))
        .collect();
    rows.extend((0..5).map(|k| member(1.6, k as f64, None)));
    let table = ensembles(&rows);
    assert_eq!(table.len(), 2, "two conditions");
    let low = &table[0];
    assert_eq!(low.theta_deg, 0.6);
    assert!(low.params.is_empty(), "the seed is not a condition");
    let walk = low.odds(Gait::Walk);
    assert_eq!(
        walk.maintained,
        Proportion {
            successes: 3,
            trials: 5
        }
    );
    assert!(close(walk.maintained.wilson_95(), (0.2307, 0.8824)));
    // Longest episodes 100, 0, 1000, 300, 0 s: median 100, max 1000.
    assert_eq!((walk.median_longest_s, walk.max_longest_s), (100.0, 1000.0));
    assert_eq!(table[1].odds(Gait::Walk).maintained.successes, 0);
    assert_eq!(table[1].odds(Gait::Trot).maintained.trials, 5);
}

#[test]
fn an_ensemble_sweep_writes_each_conditions_odds_with_its_provenance() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("e");
    let o = small_sweep(&out, "3", &["--ensemble", "2"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("ensemble.csv")).expect("ensemble.csv");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(&head[..3], ["theta_deg", "members", "p_walk"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3, "θ' 0.5, 0.6, 0.7: {text}");
    assert!(rows.iter().all(|r| r[1] == "2"), "two members each: {text}");
    let sweep = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    assert_eq!(sweep.lines().count(), 1 + 6, "a row per member");
    let meta = std::fs::read_to_string(out.join("ensemble.csv.meta.toml")).expect("sidecar");
    assert!(meta.contains("table = \"ensemble\""), "{meta}");
    assert!(meta.contains("start_jitter_rad = 0.0001"), "{meta}");
}

#[test]
fn ensemble_flags_that_cannot_work_are_usage_errors() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("e");
    let seed = format!("{SEED_KEY}=0:3:1");
    for (extra, mentions) in [
        (vec!["--ensemble", "1"], "ensemble"),
        (vec!["--jitter-rad", "0.001"], "ensemble"),
        (vec!["--ensemble", "3", "--jitter-rad", "0"], "perturbation"),
        (
            vec!["--ensemble", "3", "--param", seed.as_str()],
            "start_seed",
        ),
    ] {
        let o = small_sweep(&out, "1", &extra);
        assert_clean_failure(&o, 2, mentions);
    }
}

#[test]
fn convergence_of_ensembles_compares_the_likely_gaits_and_scores_the_worst_case() {
    use quadgait::model::RobotConfig;
    use quadgait::run::convergence::{ensemble_report_lines, refinements};

    let config = RobotConfig::load(&RobotConfig::default_path()).expect("config");
    let settings = refinements(&config);
    // θ' 0.6: walk in 3/5, 4/5, 3/5 members (likely everywhere); θ' 1.6: 3/5, 1/5, 3/5.
    let table = |walks_low: usize, walks_high: usize| -> Vec<SweepRow> {
        let mut rows: Vec<SweepRow> = (0..5)
            .map(|k| member(0.6, k as f64, (k < walks_low).then_some(500.0)))
            .collect();
        rows.extend((0..5).map(|k| member(1.6, k as f64, (k < walks_high).then_some(50.0))));
        rows
    };
    let tables = [table(3, 3), table(4, 1), table(3, 3)];
    let lines = ensemble_report_lines(&settings, &tables);
    assert!(
        lines[1].starts_with("0.60 |") && lines[1].ends_with("| yes"),
        "{lines:?}"
    );
    assert!(lines[1].contains("walk 4/5 [0.38, 0.96]"), "{lines:?}");
    assert!(
        lines[2].starts_with("1.60 |") && lines[2].ends_with("| NO"),
        "{lines:?}"
    );
    assert_eq!(lines[3], "same likely gaits in 1 of 2 conditions");
    assert_eq!(
        lines[4],
        "worst-case probability over the refinements: walk 0.60 at 0.60, walk 0.20 at 1.60"
    );
}

#[test]
fn an_ensemble_sweep_resumes_to_the_same_table() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("e");
    assert!(
        small_sweep(&out, "2", &["--ensemble", "2"])
            .status
            .success()
    );
    let first = std::fs::read(out.join("ensemble.csv")).expect("ensemble.csv");
    let again = small_sweep(&out, "2", &["--ensemble", "2"]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert!(
        String::from_utf8_lossy(&again.stdout).contains("(6 already there, 0 run now)"),
        "{}",
        String::from_utf8_lossy(&again.stdout)
    );
    assert_eq!(
        std::fs::read(out.join("ensemble.csv")).expect("again"),
        first
    );
    // Another perturbation is another setting: not resumed into the same table.
    let other = small_sweep(&out, "2", &["--ensemble", "2", "--jitter-rad", "0.001"]);
    assert_clean_failure(&other, 2, "other settings");
}
