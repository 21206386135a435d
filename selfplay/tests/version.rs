//! `selfplay --version`: the name and the package's version, exit 0.

use std::process::Command;

#[test]
fn selfplay_prints_its_version() {
    let out = Command::new(env!("CARGO_BIN_EXE_selfplay"))
        .arg("--version")
        .output()
        .unwrap();
    assert!(out.status.success());
    let want = format!("selfplay {}\n", env!("CARGO_PKG_VERSION"));
    assert_eq!(String::from_utf8_lossy(&out.stdout), want);
}
