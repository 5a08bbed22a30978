//! The shipped robots' catalogue (`quadgait::model::catalogue`) against the files it describes:
//! every `assets/robot*.toml` has an entry and is compiled in, every entry's "converged" claim is
//! what its file's recorded `# convergence:` figure supports, and docs/cli.md carries the same
//! table, so none of the three can drift.

use std::path::Path;

use quadgait::model::assets::SHIPPED;
use quadgait::model::catalogue::{
    CATALOGUE, ConvergenceClaim, RecordedConvergence, entry, markdown_table,
};

fn source(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// The robot files under `assets/` as they are on disk now.
fn robot_files_on_disk() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(source("assets"))
        .expect("assets/")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.starts_with("robot") && n.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

#[test]
fn every_robot_file_has_an_entry_and_is_compiled_in() {
    for name in robot_files_on_disk() {
        assert!(
            entry(&name).is_some(),
            "assets/{name} has no entry in CATALOGUE (crates/quadgait-core/src/model/catalogue.rs): \
             say what it shows, whether it is converged and where its figures come from"
        );
        assert!(
            SHIPPED.iter().any(|(n, _)| *n == name),
            "assets/{name} is not compiled in (SHIPPED in crates/quadgait-core/src/model/assets.rs)"
        );
    }
    let on_disk = robot_files_on_disk();
    for e in &CATALOGUE {
        assert!(
            on_disk.iter().any(|n| n == e.file_name),
            "the catalogue names assets/{}, which is not there",
            e.file_name
        );
    }
}

#[test]
fn every_converged_claim_is_what_the_file_records() {
    for e in &CATALOGUE {
        let text = std::fs::read_to_string(source("assets").join(e.file_name)).expect("robot file");
        let recorded = RecordedConvergence::parse(&text).unwrap_or_else(|| {
            panic!(
                "assets/{} has no `# convergence: N/16 (COMMAND)` or `# convergence: not measured \
                 (WHY)` line",
                e.file_name
            )
        });
        assert_eq!(
            e.convergence,
            recorded.claim(),
            "assets/{}: the catalogue says converged = {:?}, its header records {:?} (standard: \
             >= 13 of 16)",
            e.file_name,
            e.convergence,
            recorded
        );
    }
}

#[test]
fn the_recorded_line_is_read_by_the_standard() {
    let claim = |line: &str| RecordedConvergence::parse(line).map(|r| r.claim());
    assert_eq!(
        claim("# convergence: 15/16 (quadgait convergence)"),
        Some(ConvergenceClaim::Converged)
    );
    assert_eq!(
        claim("# convergence: 13/16"),
        Some(ConvergenceClaim::Converged)
    );
    assert_eq!(
        claim("# convergence: 12/16 (x)"),
        Some(ConvergenceClaim::NotConverged)
    );
    assert_eq!(
        claim("# convergence: not measured (one iteration only)"),
        Some(ConvergenceClaim::NotMeasured)
    );
    assert_eq!(claim("# convergence: 17/16"), None);
    assert_eq!(claim("# convergence: most"), None);
    assert_eq!(claim("# converged: 15/16"), None);
}

#[test]
fn docs_cli_carries_the_catalogue_table() {
    let cli = std::fs::read_to_string(source("docs/cli.md")).expect("docs/cli.md");
    let begin = "<!-- catalogue: generated from crates/quadgait-core/src/model/catalogue.rs; tests/it/catalogue.rs checks it -->\n";
    let end = "<!-- end catalogue -->";
    let start = cli.find(begin).expect("docs/cli.md's catalogue markers") + begin.len();
    let stop = start + cli[start..].find(end).expect("the end marker");
    let expected = markdown_table();
    assert!(
        cli[start..stop] == expected,
        "docs/cli.md's robot table differs from the catalogue; replace it with:\n{expected}"
    );
}

#[test]
fn robot_list_prints_every_entry() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["robot", "--list"])
        .output()
        .expect("quadgait robot --list");
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).expect("utf-8");
    for e in &CATALOGUE {
        let line = format!("assets/{} ({})", e.file_name, e.name);
        assert!(text.contains(&line), "robot --list lacks {line}:\n{text}");
        assert!(text.contains(&e.convergence_cell()), "{text}");
    }
}
