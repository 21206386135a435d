//! The repository stands on its own: no tracked file outside `data/` and the documentation names
//! a path outside the checkout (a sibling `shared` folder, a build machine's home or work
//! directory), since a fresh clone has nothing beside it.
//!
//! `cargo test --release -p rzero --test integration self_contained::`

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Path fragments that point outside a checkout. Built at run time so this file does not match.
fn outside_paths() -> Vec<String> {
    [
        ["..", "/shared"],
        ["/wo", "rk/"],
        ["/ho", "me/"],
        ["/ro", "ot/"],
        ["/Us", "ers/"],
    ]
    .iter()
    .map(|parts| parts.concat())
    .collect()
}

/// The tracked files (`git ls-files`), or every file below the root outside `target/` and
/// `.git/` when this is not a git checkout.
fn repository_files() -> Vec<PathBuf> {
    let listed = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(ROOT)
        .output()
        .ok()
        .filter(|out| out.status.success());
    match listed {
        Some(out) => out
            .stdout
            .split(|&b| b == 0)
            .filter(|name| !name.is_empty())
            .map(|name| PathBuf::from(String::from_utf8_lossy(name).as_ref()))
            .collect(),
        None => walk(Path::new(ROOT), Path::new("")),
    }
}

fn walk(root: &Path, relative: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in fs::read_dir(root.join(relative)).expect("a readable directory") {
        let entry = entry.expect("a directory entry");
        let path = relative.join(entry.file_name());
        if entry.file_type().expect("a file type").is_dir() {
            if !matches!(entry.file_name().to_str(), Some("target" | ".git")) {
                files.extend(walk(root, &path));
            }
        } else {
            files.push(path);
        }
    }
    files
}

/// Data and prose may name where things came from; code, configs and scripts may not.
fn is_checked(path: &Path) -> bool {
    let top = path.components().next().map(|c| c.as_os_str().to_owned());
    let exempt_dir = matches!(top.as_ref().and_then(|t| t.to_str()), Some("data" | "docs"));
    let prose = path.extension().is_some_and(|e| e == "md");
    !exempt_dir && !prose && path != Path::new("Cargo.lock")
}

#[test]
fn no_file_names_a_path_outside_the_repository() {
    let patterns = outside_paths();
    let files = repository_files();
    assert!(files.len() > 50, "found only {} files", files.len());
    let mut offenders = Vec::new();
    for file in files.iter().filter(|f| is_checked(f)) {
        let Ok(bytes) = fs::read(Path::new(ROOT).join(file)) else {
            continue; // listed but deleted in the working tree
        };
        let text = String::from_utf8_lossy(&bytes);
        for (n, line) in text.lines().enumerate() {
            if let Some(p) = patterns.iter().find(|p| line.contains(p.as_str())) {
                offenders.push(format!("{}:{}: names '{p}'", file.display(), n + 1));
            }
        }
    }
    assert!(offenders.is_empty(), "{}", offenders.join("\n"));
}

#[test]
fn the_check_catches_an_outside_path() {
    let line = format!("let p = \"{}/data\";", outside_paths()[0]);
    assert!(outside_paths().iter().any(|p| line.contains(p.as_str())));
    assert!(is_checked(Path::new("games/tests/x.rs")));
    assert!(!is_checked(Path::new("data/go/README.md")));
    assert!(!is_checked(Path::new("docs/results/log.md")));
}
