//! The searches of issue 20 keep their studies in SQLite: the worst-case search
//! (tools/worst_case_search.py, item 6) adds to the first call's trials on a second call instead
//! of starting over, and draws new choices; the premise search (tools/premise_search.py) scores
//! the worst swing load and reruns its best trials at refined numerics. Need python3 with
//! `pip install optuna` (.ci/run installs it); without them the tests fail, saying so, rather than
//! passing unchecked.

use std::path::Path;
use std::process::Command;

fn search(dir: &Path, args: &[&str]) -> String {
    tool(dir, "tools/worst_case_search.py", args)
}

fn tool(dir: &Path, script: &str, args: &[&str]) -> String {
    let py = std::env::var("QUADGAIT_PYTHON").unwrap_or_else(|_| "python3".into());
    let out = Command::new(&py)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join(script))
        .args([
            "--storage",
            "study.db",
            "--quadgait",
            env!("CARGO_BIN_EXE_quadgait"),
        ])
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| {
            panic!("cannot run {py} ({e}): the search test needs python3 with `pip install optuna`")
        });
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "the search failed: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The Markdown rows of `--report`, one per finished trial.
fn trial_rows(report: &str) -> Vec<String> {
    report
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| trial") && !l.starts_with("| ---"))
        .map(|l| l.split(" | ").skip(5).collect::<Vec<_>>().join(" | "))
        .collect()
}

#[test]
fn the_search_resumes_from_its_storage_and_draws_new_trials() {
    let dir = tempfile::tempdir().expect("tmp");
    let tiny = [
        "--trials",
        "1",
        "--ensemble",
        "2",
        "--duration-s",
        "2",
        "--low",
        "0.6",
        "--high",
        "1.6",
        "--jobs",
        "1",
        "--work",
        "work",
    ];
    search(dir.path(), &tiny);
    let first = trial_rows(&search(dir.path(), &["--report"]));
    assert_eq!(first.len(), 1, "{first:?}");
    search(dir.path(), &tiny);
    let report = search(dir.path(), &["--report"]);
    let both = trial_rows(&report);
    assert_eq!(both.len(), 2, "the second call adds to the study: {report}");
    assert!(
        both.contains(&first[0]),
        "the first trial is kept: {report}"
    );
    assert_ne!(
        both[0], both[1],
        "the resumed search draws other choices: {report}"
    );
    assert!(
        !dir.path().join("work/trial_0000").exists(),
        "trial folders are removed"
    );
}

#[test]
fn the_premise_search_scores_the_worst_swing_and_refines_its_best_trial() {
    let dir = tempfile::tempdir().expect("tmp");
    let premise = |args: &[&str]| tool(dir.path(), "tools/premise_search.py", args);
    let tiny = [
        "--trials",
        "2",
        "--duration-s",
        "3",
        "--theta",
        "1.4",
        "--jobs",
        "1",
        "--work",
        "work",
    ];
    premise(&tiny);
    premise(&["--refine", "1", "--jobs", "1", "--work", "work"]);
    let report = premise(&["--report"]);
    let rows: Vec<Vec<&str>> = report
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| trial") && !l.starts_with("| ---"))
        .map(|l| l.split(" | ").collect())
        .collect();
    assert_eq!(rows.len(), 2, "{report}");
    // Best first: the refined trial shows shipped / 2x iterations / half step.
    let best: Vec<f64> = rows[0][1]
        .split(" / ")
        .map(|v| v.parse().expect("a load in newtons"))
        .collect();
    assert_eq!(best.len(), 3, "the best trial is refined: {report}");
    let other: f64 = rows[1][1].parse().expect("the other trial is not refined");
    assert!(best[0] <= other, "sorted by the worst swing load: {report}");
    assert!(
        best.iter().all(|&n| n > 0.0 && n <= 10.0),
        "a swing load in newtons, 10 for a fall: {report}"
    );
    assert!(
        !dir.path().join("work/trial_0000").exists(),
        "trial folders are removed"
    );
}
