//! Random openings: a few uniformly random plies before a game proper, for evaluation matches
//! (so deterministic players do not replay one game) and for self-play (so the network also
//! learns positions its own play never reaches, such as those a match's random opening makes).

use rand::Rng;
use rzero_engine::Game;

/// `game` after up to `plies` uniformly random plies; it stops early rather than play a ply
/// that would end the game.
pub fn random_opening<G: Game, R: Rng + ?Sized>(game: &G, plies: usize, rng: &mut R) -> G {
    let mut position = game.clone();
    let mut buf = Vec::new();
    for _ in 0..plies {
        let mut next = position.clone();
        match position.random_action(rng, &mut buf) {
            Some(action) => next.play(action),
            None => break,
        }
        if next.status().is_over() {
            break;
        }
        position = next;
    }
    position
}
