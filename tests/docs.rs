//! Docs that cannot drift: `docs/source.md` lists every source file and names none that is
//! gone, and `docs/network.md`'s GPU build command selects the packages with the binaries.

use std::collections::BTreeSet;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The crates whose sources, benches and examples `docs/source.md` lists.
const CRATES: [&str; 4] = ["engine", "games", "selfplay", "arena"];
const FOLDERS: [&str; 3] = ["src", "benches", "examples"];

fn read(path: &str) -> String {
    std::fs::read_to_string(Path::new(ROOT).join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every file `docs/source.md` names, from the repository root: a crate's section names files
/// in its `src/` (`benches/...` and `examples/...` in the crate), the `tests/` section in `tests/`.
fn documented() -> Vec<String> {
    let mut section = None;
    let mut files = Vec::new();
    for line in read("docs/source.md").lines() {
        if let Some(heading) = line.strip_prefix("## `") {
            section = heading.split('/').next().map(str::to_owned);
            continue;
        }
        let Some(krate) = &section else { continue };
        // Code spans are the odd pieces between backticks.
        let names = line.split('`').skip(1).step_by(2);
        for name in names.filter(|n| is_file_name(n)) {
            files.push(match krate.as_str() {
                "tests" => format!("tests/{name}"),
                _ if name.starts_with("benches/") || name.starts_with("examples/") => {
                    format!("{krate}/{name}")
                }
                _ => format!("{krate}/src/{name}"),
            });
        }
    }
    files
}

/// Whether a code span names a source file (not a command line that mentions one).
fn is_file_name(span: &str) -> bool {
    !span.contains(' ') && (span.ends_with(".rs") || span.ends_with(".py"))
}

/// Every `.rs` file under `dir` (from the repository root) into `out`.
fn rust_files(dir: &Path, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let relative = path.strip_prefix(ROOT).unwrap();
            out.push(relative.to_string_lossy().replace('\\', "/"));
        }
    }
}

#[test]
fn source_md_lists_every_source_file() {
    let listed: BTreeSet<String> = documented().into_iter().collect();
    let mut files = Vec::new();
    for krate in CRATES {
        for folder in FOLDERS {
            rust_files(&Path::new(ROOT).join(krate).join(folder), &mut files);
        }
    }
    files.sort();
    let missing: Vec<&str> = files
        .iter()
        .filter(|f| !listed.contains(*f))
        .map(String::as_str)
        .collect();
    assert!(
        missing.is_empty(),
        "docs/source.md does not list: {}",
        missing.join(", ")
    );
}

#[test]
fn source_md_names_only_files_that_exist() {
    let gone: Vec<String> = documented()
        .into_iter()
        .filter(|f| !Path::new(ROOT).join(f).is_file())
        .collect();
    assert!(
        gone.is_empty(),
        "docs/source.md names files that do not exist: {}",
        gone.join(", ")
    );
}

/// At the workspace root, `cargo build --features wgpu` builds the root package only, which has
/// no binary: the command must select the binaries' packages, and each must forward `wgpu`.
#[test]
fn network_md_gpu_build_command_selects_the_binaries() {
    let doc = read("docs/network.md");
    let command = doc
        .split('`')
        .find(|span| span.starts_with("cargo build") && span.contains("--features wgpu"))
        .expect("docs/network.md gives the GPU build command");
    for krate in ["selfplay", "arena"] {
        let selected =
            command.contains("--workspace") || command.contains(&format!("-p rzero-{krate}"));
        assert!(selected, "`{command}` does not build {krate}'s binaries");
        let manifest = read(&format!("{krate}/Cargo.toml"));
        assert!(manifest.contains("[[bin]]"), "{krate} has no binary");
        assert!(
            manifest.contains(r#"wgpu = ["rzero-engine/wgpu"]"#),
            "{krate} does not forward the wgpu feature"
        );
    }
}
