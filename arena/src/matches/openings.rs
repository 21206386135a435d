//! Random openings: a few forced first plies, so that deterministic players do not repeat the
//! same game, and so each pair of games compares the players from the same start.

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::Action;
use rzero_engine::opening::random_line;

use crate::games::ArenaGame;

/// Whole openings tried before accepting a shorter one.
const ATTEMPTS: u64 = 100;

/// `plies` random legal moves from `start`, seeded; never one that ends the game or that the
/// game rules out of openings. A position where no such line exists gets the longest line found.
pub fn random_opening<G: ArenaGame>(start: &G, plies: usize, seed: u64) -> Vec<Action> {
    let mut best = Vec::new();
    for attempt in 0..ATTEMPTS {
        let mut rng = SmallRng::seed_from_u64(crate::matches::schedule::mix(seed, attempt));
        let line = random_line(start, plies, &mut rng, |game, a| game.opening_move_ok(a));
        if line.len() == plies {
            return line;
        }
        if line.len() > best.len() {
            best = line;
        }
    }
    best
}
