//! Pascal Pons' six connect-four benchmark sets (1,000 positions each with exact scores),
//! compiled in from the repository's `data/connect4/` so the binaries need no data directory.
//! `data/connect4/README.md` gives the line format and the score convention.

use std::path::Path;

use super::Connect4;

/// One of Pons' sets: its file name, his label for it and its text.
#[derive(Clone, Copy, Debug)]
pub struct PonsSet {
    /// The file name, e.g. `Test_L1_R3`.
    pub file: &'static str,
    /// Pons' name for it, e.g. `Begin-Hard`.
    pub label: &'static str,
    text: &'static str,
}

/// A position of a set with its exact score for the side to move (Pons' convention).
#[derive(Clone, Debug)]
pub struct PonsPosition {
    /// The moves from the empty board, columns `1`..`7`.
    pub moves: String,
    /// The position they reach.
    pub game: Connect4,
    /// Its exact score.
    pub score: i32,
}

/// A set that is unknown or cannot be read, or a line of one that does not parse; the message
/// names the set and the line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct PonsError(pub String);

macro_rules! set {
    ($file:literal, $label:literal) => {
        PonsSet {
            file: $file,
            label: $label,
            text: include_str!(concat!("../../../data/connect4/", $file)),
        }
    };
}

/// The six sets, easiest first.
pub const SETS: [PonsSet; 6] = [
    set!("Test_L3_R1", "End-Easy"),
    set!("Test_L2_R1", "Middle-Easy"),
    set!("Test_L2_R2", "Middle-Medium"),
    set!("Test_L1_R1", "Begin-Easy"),
    set!("Test_L1_R2", "Begin-Medium"),
    set!("Test_L1_R3", "Begin-Hard"),
];

impl PonsSet {
    /// The set with file name `file`.
    pub fn named(file: &str) -> Result<&'static PonsSet, PonsError> {
        SETS.iter().find(|s| s.file == file).ok_or_else(|| {
            let names: Vec<&str> = SETS.iter().map(|s| s.file).collect();
            PonsError(format!(
                "no Pons set '{file}' (known: {})",
                names.join(", ")
            ))
        })
    }

    /// `Test_L1_R3 (Begin-Hard)`.
    pub fn title(&self) -> String {
        format!("{} ({})", self.file, self.label)
    }

    /// Every position of the compiled-in set.
    pub fn positions(&self) -> Result<Vec<PonsPosition>, PonsError> {
        parse(self.file, self.text)
    }

    /// The same set read from `dir` instead (a `--data DIR` override).
    pub fn read_from(&self, dir: &Path) -> Result<Vec<PonsPosition>, PonsError> {
        let path = dir.join(self.file);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| PonsError(format!("cannot read {}: {e}", path.display())))?;
        parse(&path.display().to_string(), &text)
    }
}

/// Parses a set's text (`<moves> <score>` a line); `source` names it in errors.
pub fn parse(source: &str, text: &str) -> Result<Vec<PonsPosition>, PonsError> {
    text.lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(i, line)| {
            let bad = |why: String| PonsError(format!("{source}:{}: {why}", i + 1));
            let mut fields = line.split_whitespace();
            let (Some(moves), Some(score), None) = (fields.next(), fields.next(), fields.next())
            else {
                return Err(bad(format!("expected '<moves> <score>', got '{line}'")));
            };
            let game = Connect4::from_moves(moves).map_err(|e| bad(e.to_string()))?;
            let score = score
                .parse()
                .map_err(|_| bad(format!("'{score}' is not a score")))?;
            Ok(PonsPosition {
                moves: moves.to_string(),
                game,
                score,
            })
        })
        .collect()
}
