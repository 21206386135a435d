//! Games between players, played and scored one way for self-play's evaluation and the arena:
//! [`Contestant`] (anything that sits at a board: a [`crate::bot::Bot`] through [`BotSeat`],
//! an external engine, a person), [`play_game`] (one game, to the end or the first failure),
//! [`play_on`] (a game resumed) and [`play_pairs`] (pairs of games from one random opening,
//! colours swapped).

mod contestant;
mod pairs;
mod runner;

pub use contestant::{BotSeat, Contestant, Failure, Turn};
pub use pairs::{PairedGame, mean_score, play_pairs};
pub use runner::{Ending, Loss, Played, Seats, play_game, play_on};

#[cfg(test)]
mod tests;
