//! `--version` on `play` and `arena`: the name and the package's version, exit 0.

use std::process::Command;

fn version_of(binary: &str, name: &str) {
    let out = Command::new(binary).arg("--version").output().unwrap();
    assert!(out.status.success(), "{name} --version");
    let want = format!("{name} {}\n", env!("CARGO_PKG_VERSION"));
    assert_eq!(String::from_utf8_lossy(&out.stdout), want);
}

#[test]
fn play_and_arena_print_their_version() {
    version_of(env!("CARGO_BIN_EXE_play"), "play");
    version_of(env!("CARGO_BIN_EXE_arena"), "arena");
}
