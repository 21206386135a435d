//! Scores split by what the random opening handed each player: a won, drawn or lost position,
//! as the judge solves the position after the opening plies. A player that only loses where the
//! opening lost for it scores 100% from its won positions; one that throws wins away does not.

use std::collections::HashMap;

use rayon::prelude::*;
use rzero_engine::report::progress;
use rzero_games::connect4::Outcome;

use super::judge::Judged;
use super::replay::{mover, name, replay};
use crate::analysis::error::AnalysisError;
use crate::formats::records::{GameRecord, Side};

/// One player's games and points after openings of each class.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OpeningSplit {
    /// The player's spec.
    pub player: String,
    /// Games after a won, drawn and lost opening (for this player), in that order.
    pub games: [usize; 3],
    /// The points it scored in them (1 a win, 0.5 a draw).
    pub points: [f64; 3],
}

/// The index in [`OpeningSplit::games`] of a class.
fn slot(class: Outcome) -> usize {
    match class {
        Outcome::Win => 0,
        Outcome::Draw => 1,
        Outcome::Loss => 2,
    }
}

/// The class of the same position for the other player.
fn flip(class: Outcome) -> Outcome {
    match class {
        Outcome::Win => Outcome::Loss,
        Outcome::Draw => Outcome::Draw,
        Outcome::Loss => Outcome::Win,
    }
}

/// Solves each distinct opening of `records` (for the side to move after it) on the rayon pool.
fn solve_openings<G: Judged>(
    records: &[GameRecord],
    show_progress: bool,
) -> Result<HashMap<&[String], Outcome>, AnalysisError> {
    let mut openings: Vec<&GameRecord> = records.iter().filter(|r| !r.opening.is_empty()).collect();
    if openings.is_empty() {
        return Err(AnalysisError::NoOpenings);
    }
    openings.sort_by(|a, b| a.opening.cmp(&b.opening));
    openings.dedup_by(|a, b| a.opening == b.opening);
    let bar = progress::bar(
        openings.len() as u64,
        show_progress,
        "{msg} [{bar:30}] {pos}/{len}, ETA {eta}",
    );
    bar.set_message("solving openings");
    let solved = openings
        .par_iter()
        .map_init(G::judge, |judge, record| {
            let position: G = replay(record, record.opening.len())?;
            let class = G::outcome(judge, &position)?;
            bar.inc(1);
            Ok((record.opening.as_slice(), class))
        })
        .collect::<Result<_, AnalysisError>>();
    bar.finish_and_clear();
    solved
}

/// Each player's games and points by the class its opening handed it; games without an opening
/// are left out.
pub fn split<G: Judged>(
    records: &[GameRecord],
    show_progress: bool,
) -> Result<Vec<OpeningSplit>, AnalysisError> {
    let classes = solve_openings::<G>(records, show_progress)?;
    let mut splits: Vec<OpeningSplit> = Vec::new();
    for record in records.iter().filter(|r| !r.opening.is_empty()) {
        let to_move = mover(record, record.opening.len());
        let class = classes[record.opening.as_slice()];
        let score_a = record.outcome.score_for_a(record.first_mover);
        for (side, points) in [(Side::A, score_a), (Side::B, 1.0 - score_a)] {
            let own = if side == to_move { class } else { flip(class) };
            let player = name(record, side);
            let i = match splits.iter().position(|s| s.player == player) {
                Some(i) => i,
                None => {
                    let player = player.to_string();
                    splits.push(OpeningSplit {
                        player,
                        ..Default::default()
                    });
                    splits.len() - 1
                }
            };
            splits[i].games[slot(own)] += 1;
            splits[i].points[slot(own)] += points;
        }
    }
    Ok(splits)
}

/// The split as a table: games and score after won, drawn and lost openings.
pub fn split_report(splits: &[OpeningSplit]) -> String {
    let mut out = format!(
        "{:<40} {:>9} {:>7} {:>9} {:>7} {:>9} {:>7}\n",
        "Player", "Won open", "Score", "Drawn", "Score", "Lost", "Score"
    );
    for s in splits {
        out += &format!("{:<40}", s.player);
        for k in 0..3 {
            let score = match s.games[k] {
                0 => "-".to_string(),
                n => format!("{:.1}%", 100.0 * s.points[k] / n as f64),
            };
            out += &format!(" {:>9} {score:>7}", s.games[k]);
        }
        out += "\n";
    }
    out + "Won open / Drawn / Lost: games whose opening handed the player a won, drawn or lost position.\n"
}
