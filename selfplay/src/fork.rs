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
    /// probability 1/k, so each is kept with equal chance. Draws nothing when `draw` is false.
    pub fn offer(&mut self, position: &G, played: Action, draw: bool, rng: &mut SmallRng) {
        if !draw {
            return;
        }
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
    /// after a random legal move other than the one played there, never one that ends the game.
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
