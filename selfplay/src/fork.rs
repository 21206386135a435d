//! Forks, KataGo's side branches: some self-play games start from a position of an earlier game
//! with a different move played there, so the network also meets the replies its own play never
//! chooses, at every depth of the game and not only in the opening.
//!
//! Each game keeps one of its positions, drawn uniformly by reservoir sampling as it goes, with
//! the move it played there. A finished game hands that position to its thread's queue; a new
//! game starts from the newest queued one with probability `fork_fraction`, after one uniformly
//! random legal move other than the one played (never a move that ends the game).

use std::collections::VecDeque;

use rand::Rng;
use rand::rngs::SmallRng;
use rzero_engine::opening::random_line;
use rzero_engine::{Action, Game};

/// The position a game offers as a fork, drawn uniformly among those it has played from.
pub struct ForkPoint<G> {
    kept: Option<(G, Action)>,
    seen: u64,
}

impl<G> Default for ForkPoint<G> {
    /// No position yet.
    fn default() -> ForkPoint<G> {
        ForkPoint {
            kept: None,
            seen: 0,
        }
    }
}

impl<G: Game> ForkPoint<G> {
    /// Offers `position`, where `played` is about to be played: the k-th offer is kept with
    /// probability 1/k, so each is kept with equal chance.
    pub fn offer(&mut self, position: &G, played: Action, rng: &mut SmallRng) {
        self.seen += 1;
        if rng.random_range(0..self.seen) == 0 {
            self.kept = Some((position.clone(), played));
        }
    }
}

/// One thread's queue of fork points from its finished games, newest last.
pub struct Forks<G> {
    queue: VecDeque<(G, Action)>,
    capacity: usize,
    fraction: f64,
}

impl<G: Game> Forks<G> {
    /// A queue of at most `capacity` points, used for a `fraction` of new games.
    pub fn new(fraction: f64, capacity: usize) -> Forks<G> {
        Forks {
            queue: VecDeque::with_capacity(capacity),
            capacity: capacity.max(1),
            fraction,
        }
    }

    /// Queues a finished game's point, dropping the oldest when full.
    pub fn push(&mut self, point: ForkPoint<G>) {
        let Some(kept) = point.kept else { return };
        if self.queue.len() == self.capacity {
            self.queue.pop_front();
        }
        self.queue.push_back(kept);
    }

    /// Whether forks are on: when not, nothing is drawn from the random stream.
    pub fn enabled(&self) -> bool {
        self.fraction > 0.0
    }

    /// A new game's start when this one is drawn to be a fork and a point is queued: the point
    /// after a random legal move other than the one played there; `None` (a fresh game) when
    /// the move drawn would end the game.
    pub fn start(&mut self, rng: &mut SmallRng) -> Option<G> {
        if !self.enabled() || self.queue.is_empty() || rng.random::<f64>() >= self.fraction {
            return None;
        }
        let (mut position, played) = self.queue.pop_back()?;
        let line = random_line(&position, 1, rng, |_, a| a != played);
        let &action = line.first()?;
        position.play(action);
        Some(position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rzero_games::tictactoe::TicTacToe;

    /// The positions after 0, 1, .. `n - 1` plies of the line a1, b1, c1, ...
    fn line(n: usize) -> Vec<TicTacToe> {
        let mut game = TicTacToe::default();
        let mut out = vec![game];
        for action in 0..n - 1 {
            game.play(action);
            out.push(game);
        }
        out
    }

    #[test]
    fn every_offered_position_is_kept_equally_often() {
        let mut rng = SmallRng::seed_from_u64(7);
        let positions = line(5);
        let mut kept = [0u32; 5];
        for _ in 0..4000 {
            let mut point = ForkPoint::default();
            for (ply, p) in positions.iter().enumerate() {
                point.offer(p, ply, &mut rng);
            }
            kept[point.kept.expect("one kept").0.ply()] += 1;
        }
        // 800 expected each, standard deviation 25.
        assert!(kept.iter().all(|&k| (700..=900).contains(&k)), "{kept:?}");
    }

    #[test]
    fn a_fork_plays_another_move_and_never_ends_the_game() {
        let mut rng = SmallRng::seed_from_u64(3);
        // X (a1 b1) to move against O (a2 b2), who threatens c2, the move played: of the other
        // moves c1 would win, so only a3, b3 and c3 may start a fork.
        let mut position = TicTacToe::default();
        for action in [0, 3, 1, 4] {
            position.play(action);
        }
        let mut forks = Forks::new(0.99, 4);
        let mut starts = Vec::new();
        for _ in 0..50 {
            let mut point = ForkPoint::default();
            point.offer(&position, 5, &mut rng);
            forks.push(point);
            if let Some(start) = forks.start(&mut rng) {
                assert_eq!(start.ply(), 5);
                assert!(
                    !start.status().is_over(),
                    "the winning c1 is never the fork's move"
                );
                starts.push(start.hash());
            }
        }
        let mut taken = position;
        taken.play(5);
        // A draw of c1 (about 1 in 4) gives no fork: that game starts fresh.
        assert!(
            starts.len() > 25 && !starts.contains(&taken.hash()),
            "{}",
            starts.len()
        );
        starts.sort_unstable();
        starts.dedup();
        assert_eq!(starts.len(), 3, "a3, b3 and c3 all turn up");
        let mut off = Forks::new(0.0, 4);
        let mut point = ForkPoint::default();
        point.offer(&position, 5, &mut rng);
        off.push(point);
        assert!(off.start(&mut rng).is_none(), "fraction 0 never forks");
    }
}
