//! The headless build: with `--no-default-features` (no `gui`), quadgait builds without wgpu,
//! winit or egui, for cluster nodes that run sweeps and have no display stack.

use std::process::Command;

fn cargo() -> Command {
    let mut c = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

#[test]
fn the_headless_build_has_no_graphics_stack_in_its_dependency_tree() {
    let out = cargo()
        .args(["tree", "--offline", "--no-default-features", "-e", "normal"])
        .args(["--prefix", "none"])
        .output()
        .expect("cargo runs");
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(tree.starts_with("quadgait "), "{tree}");
    assert!(tree.contains("rapier3d "), "the physics is there: {tree}");
    for gui in ["wgpu ", "winit ", "egui ", "egui-wgpu ", "egui_plot "] {
        assert!(
            !tree.lines().any(|l| l.starts_with(gui)),
            "{gui}in the headless tree"
        );
    }
    // And the default build does have them: the check above can fail.
    let full = cargo()
        .args(["tree", "--offline", "-e", "normal", "--prefix", "none"])
        .output()
        .expect("cargo runs");
    assert!(String::from_utf8_lossy(&full.stdout).contains("\nwgpu "));
}

/// Type-checks the library, the binary and the tests without `gui`, in a target folder of its
/// own (the outer `cargo test` holds the default one).
#[test]
fn the_headless_build_compiles_with_its_tests() {
    let out = cargo()
        .args([
            "check",
            "--offline",
            "--quiet",
            "--no-default-features",
            "--all-targets",
        ])
        .args(["--target-dir", "target/headless"])
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo check --no-default-features failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
