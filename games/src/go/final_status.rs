//! The end of a game as players count it: which stones are dead, which live in seki, and the
//! area score once the dead are taken off.
//!
//! The owners come from a network's ownership head where the caller has one
//! ([`Go::status_from`]); otherwise they are estimated the classic way, by Monte Carlo playouts
//! (as Go programs did before ownership heads): from the position, both sides play uniformly
//! random legal moves that never fill their own true eye (see `eyes`) nor put a chain of their
//! own of two or more stones in atari (so seki survives), passing only when no other move is
//! left, until two passes; every point's final owner is counted (Tromp-Taylor
//! area) and averaged over the playouts. A chain is dead when its points end the opponent's in
//! more than two thirds of the playouts. A live chain is in seki when, with the dead taken off, it
//! borders an empty region that touches both colours: at the end of an area-scoring game both
//! sides have filled the neutral points, so those left are the shared liberties of a seki.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::{Action, Game, Status};

use super::board::{BLACK, EMPTY};
use super::history::Positions;
use super::{Go, eyes, score};

/// Playouts per estimate where the caller has no reason to choose: the dead chains of finished
/// 9x9 games are settled well before that.
pub const PLAYOUTS: usize = 400;

/// A chain is dead when its mean ownership, from its own colour's side, is below this: its
/// points end the opponent's in more than two thirds of the playouts. Unsettled stones, which
/// random play captures about as often as not, count as alive.
const DEAD_BELOW: f32 = -1.0 / 3.0;

/// Plies a playout may run, per point of the board, before it is counted as it stands.
const PLAYOUT_PLIES_PER_POINT: usize = 3;

/// The final status of a position's stones and its score.
#[derive(Clone, Debug, PartialEq)]
pub struct FinalStatus {
    /// Each point's mean final owner over the playouts, in action order: 1 Black, -1 White.
    pub ownership: Vec<f32>,
    /// The stones judged dead, in action order.
    pub dead: Vec<Action>,
    /// The live stones in seki, in action order.
    pub seki: Vec<Action>,
    /// Black's area minus White's minus komi, with the dead stones taken off.
    pub score: f32,
}

impl FinalStatus {
    /// The stones neither dead nor in seki, in action order.
    pub fn alive(&self, go: &Go) -> Vec<Action> {
        (0..go.pass_action())
            .filter(|&a| go.stone_at(a).is_some())
            .filter(|a| !self.dead.contains(a) && !self.seki.contains(a))
            .collect()
    }
}

impl Go {
    /// The final status of the position, estimated over `playouts` random playouts seeded by
    /// `seed` (see the module documentation).
    pub fn estimate_end(&self, playouts: usize, seed: u64) -> FinalStatus {
        self.status_from(self.ownership(playouts, seed))
    }

    /// The final status of the position given each point's expected final owner in action
    /// order (1 Black, -1 White), from playouts or an ownership head: a chain is dead when its
    /// mean owner, from its own colour's side, is below [`DEAD_BELOW`].
    pub fn status_from(&self, ownership: Vec<f32>) -> FinalStatus {
        assert_eq!(ownership.len(), self.pass_action(), "one owner per point");
        let n = self.size();
        let mut dead_points = Vec::new();
        let mut dead = Vec::new();
        for a in 0..n * n {
            let p = self.board.point(a);
            let colour = self.board.colour(p);
            if colour == EMPTY {
                continue;
            }
            let sign = if colour == BLACK { 1.0 } else { -1.0 };
            if sign * self.chain_ownership(p, &ownership) < DEAD_BELOW {
                dead_points.push(p);
                dead.push(a);
            }
        }
        let (black, white) = score::area_without(&self.board, &dead_points);
        let seki = score::seki(&self.board, &dead_points);
        FinalStatus {
            ownership,
            dead,
            seki,
            score: black as f32 - white as f32 - self.config.komi,
        }
    }

    /// The mean of `ownership` over the chain of the stone at padded point `p`.
    fn chain_ownership(&self, p: usize, ownership: &[f32]) -> f32 {
        let root = self.board.chain_of(p);
        let (sum, count) = (ownership.iter().enumerate())
            .filter(|&(a, _)| self.board.chain_of(self.board.point(a)) == root)
            .fold((0.0, 0), |(sum, count), (_, &o)| (sum + o, count + 1));
        sum / count as f32
    }

    /// Each point's mean final owner (1 Black, -1 White) over `playouts` random playouts.
    pub fn ownership(&self, playouts: usize, seed: u64) -> Vec<f32> {
        let cells = self.pass_action();
        let mut rng = SmallRng::seed_from_u64(seed);
        let mut total = vec![0i32; cells];
        let mut owners = vec![0i8; cells];
        let mut buf = Vec::with_capacity(cells);
        let start = self.playout_start();
        let mut game = start.clone();
        for _ in 0..playouts {
            game.clone_from(&start);
            while !game.status().is_over() {
                let action = game.playout_action(&mut rng, &mut buf);
                game.play_action(action);
            }
            score::owners(&game.board, &mut owners);
            for (t, &o) in total.iter_mut().zip(&owners) {
                *t += i32::from(o);
            }
        }
        let scale = 1.0 / playouts.max(1) as f32;
        total.iter().map(|&t| t as f32 * scale).collect()
    }

    /// The position as playouts start from it: the game open again even if it ended, with
    /// room for a playout's plies, and simple ko only (no history to copy each time).
    fn playout_start(&self) -> Go {
        let mut start = self.clone();
        start.config.superko = false;
        start.positions = Positions::new(0);
        start.passes = 0;
        start.outcome = Status::Ongoing;
        start.limit = start.ply + PLAYOUT_PLIES_PER_POINT * self.pass_action();
        start
    }

    /// A uniformly random legal move that neither fills the mover's own true eye nor puts a
    /// chain of its own in atari (see `Board::is_self_atari`); pass when there is none.
    fn playout_action<R: Rng>(&self, rng: &mut R, buf: &mut Vec<u16>) -> Action {
        buf.clear();
        buf.extend_from_slice(self.board.empties());
        let colour = self.colour();
        while !buf.is_empty() {
            let p = buf.swap_remove(rng.random_range(0..buf.len())) as usize;
            if !self.is_legal_point(p) || eyes::is_true_eye(&self.board, p, colour) {
                continue;
            }
            let probe = self.board.probe(p, colour);
            if !self.board.is_self_atari(p, colour, &probe) {
                return self.board.action(p);
            }
        }
        self.pass_action()
    }
}
