//! Pairs of games: both from the same random opening, each player moving first in one, so a
//! score over pairs does not favour whoever had the better colour or opening.

use std::sync::atomic::AtomicBool;

use rand::Rng;

use super::{Contestant, Played, play_game};
use crate::game::{Game, Player};
use crate::opening::random_line;

/// One game of a pair, seen from the first contestant `a`.
#[derive(Clone, Debug)]
pub struct PairedGame<G> {
    /// The game.
    pub played: Played<G>,
    /// The side `a` played.
    pub a_side: Player,
}

impl<G: Game> PairedGame<G> {
    /// `a`'s points: 1 for a win, 1/2 for a draw, 0 for a loss.
    pub fn a_points(&self) -> f64 {
        let value = self.played.ending.status().value_for(self.a_side);
        f64::from(value.unwrap_or(0.0) + 1.0) / 2.0
    }
}

/// Plays `games` games of `a` against `b` from `start`, in pairs: each pair opens with the same
/// `opening_plies` random plies from `rng`, `a` playing [`Player::First`] in the pair's first
/// game and [`Player::Second`] in its second (an odd last game is a lone first half). Game `i` seeds both players
/// with `i`.
pub fn play_pairs<G: Game, R: Rng + ?Sized>(
    start: &G,
    [a, b]: [&mut dyn Contestant<G>; 2],
    games: usize,
    opening_plies: usize,
    rng: &mut R,
) -> Vec<PairedGame<G>> {
    let never = AtomicBool::new(false);
    let mut opening = Vec::new();
    let mut out = Vec::with_capacity(games);
    for i in 0..games {
        let a_first = i % 2 == 0;
        if a_first {
            opening = random_line(start, opening_plies, rng, |_, _| true);
        }
        let seats: [&mut dyn Contestant<G>; 2] = if a_first {
            [&mut *a, &mut *b]
        } else {
            [&mut *b, &mut *a]
        };
        let played = play_game(start, &opening, seats, [i as u64; 2], &never)
            .expect("a game that is never stopped finishes");
        // Seats are by side: the first is `Player::First`'s.
        let a_side = if a_first {
            Player::First
        } else {
            Player::Second
        };
        out.push(PairedGame { played, a_side });
    }
    out
}

/// `a`'s mean points per game over `games` (0 for none).
pub fn mean_score<G: Game>(games: &[PairedGame<G>]) -> f64 {
    if games.is_empty() {
        return 0.0;
    }
    games.iter().map(PairedGame::a_points).sum::<f64>() / games.len() as f64
}
