//! The Python tools' shared lookup of the quadgait binary (tools/qg.py): a checkout without a
//! build finds `quadgait` on PATH, and says what it tried when there is none.

use std::path::Path;
use std::process::Command;

/// Runs a copy of tools/qg.py from a checkout at `root` (no target/ folder) with `path` as PATH.
fn lookup(root: &Path, path: &str) -> std::process::Output {
    let tools = root.join("tools");
    std::fs::create_dir_all(&tools).expect("tools");
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools/qg.py");
    std::fs::copy(src, tools.join("qg.py")).expect("copy qg.py");
    Command::new(Path::new(&which_dir("python3")).join("python3"))
        .arg(tools.join("qg.py"))
        .env("PATH", path)
        .env_remove("QUADGAIT_BIN")
        .output()
        .expect("python3 runs")
}

#[test]
fn a_checkout_without_a_build_finds_quadgait_on_path() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bin = dir.path().join("bin");
    std::fs::create_dir_all(&bin).expect("bin");
    let fake = bin.join("quadgait");
    std::fs::write(&fake, "#!/bin/sh\n").expect("fake");
    let mut perms = std::fs::metadata(&fake).expect("meta").permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o755);
    std::fs::set_permissions(&fake, perms).expect("chmod");
    let python_dir = format!("{}:/usr/bin:/bin", which_dir("python3"));
    let checkout = dir.path().join("checkout");
    let o = lookup(&checkout, &format!("{}:{python_dir}", bin.display()));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        fake.to_string_lossy()
    );

    let o = lookup(&checkout, &python_dir);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("nor quadgait on PATH"), "{err}");
}

/// The folder python3 is in, so PATH can hold it and nothing else of ours.
fn which_dir(name: &str) -> String {
    let o = Command::new("sh")
        .args(["-c", &format!("command -v {name}")])
        .output()
        .expect("sh");
    let p = String::from_utf8_lossy(&o.stdout).trim().to_owned();
    Path::new(&p)
        .parent()
        .expect("a folder")
        .to_string_lossy()
        .into_owned()
}
