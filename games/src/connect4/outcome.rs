//! What perfect play leads to, ignoring how fast: the class of a Pons score.

use std::cmp::Ordering;

/// The class of a score: what perfect play leads to, ignoring how fast.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Outcome {
    /// The side to move loses.
    Loss,
    /// Draw.
    Draw,
    /// The side to move wins.
    Win,
}

impl Outcome {
    /// The class of a Pons score: its sign.
    pub fn of_score(score: i32) -> Outcome {
        match score.cmp(&0) {
            Ordering::Less => Outcome::Loss,
            Ordering::Equal => Outcome::Draw,
            Ordering::Greater => Outcome::Win,
        }
    }
}
