//! Ground-truth data for the connect-four tests and the solver bench (`mod connect4_support;`).
#![allow(dead_code)] // The solver bench includes this module and uses only part of it.

use std::fs;
use std::path::PathBuf;

use rzero_games::connect4::pons::{PonsPosition, PonsSet, SETS};

/// Pascal Pons' six benchmark sets, easiest first (see `data/connect4/README.md`).
pub const PONS_SETS: [&str; 6] = [
    SETS[0].file,
    SETS[1].file,
    SETS[2].file,
    SETS[3].file,
    SETS[4].file,
    SETS[5].file,
];

/// The path of a file under the repository's `data/` folder.
pub fn data_path(relative: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../data")).join(relative)
}

/// The whitespace-separated fields of each line that is neither blank nor a `#` comment.
pub fn data_rows(relative: &str) -> Vec<Vec<String>> {
    let path = data_path(relative);
    let text =
        fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.lines()
        .map(str::trim)
        .filter(|line| !line.is_empty() && !line.starts_with('#'))
        .map(|line| line.split_whitespace().map(String::from).collect())
        .collect()
}

/// One position of a Pons set with its exact score.
pub type PonsCase = PonsPosition;

/// Every position of the Pons set `name` (e.g. `"Test_L3_R1"`), read from `data/connect4/`.
pub fn pons_set(name: &str) -> Vec<PonsCase> {
    let set = PonsSet::named(name).unwrap_or_else(|e| panic!("{e}"));
    set.read_from(&data_path("connect4"))
        .unwrap_or_else(|e| panic!("{e}"))
}
