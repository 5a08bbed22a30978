//! Records the git commit the binary is built from, for the provenance sidecars
//! (`run::provenance`): "unknown" outside a git checkout.
use std::path::Path;
use std::process::Command;

fn main() {
    let commit = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=QUADGAIT_GIT_COMMIT={commit}");
    // Rebuild when HEAD moves (only watch files that exist: a missing one reruns every build).
    for watched in ["../../.git/HEAD", "../../.git/refs/heads"] {
        if Path::new(watched).exists() {
            println!("cargo:rerun-if-changed={watched}");
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
