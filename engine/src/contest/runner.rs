//! One game between two contestants, to the end or to the first failure.
//!
//! A player that sends an illegal move, fails (a crashed engine, a refused command), runs out of
//! time or resigns loses the game; the reason is kept for the record.

use std::sync::atomic::{AtomicBool, Ordering};

use super::{Contestant, Failure, Turn};
use crate::game::{Action, Game, Player, Status};

/// Why a player lost before the rules ended the game.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Loss {
    /// It sent this illegal move.
    #[error("illegal move {0}")]
    Illegal(String),
    /// It failed so.
    #[error("{0}")]
    Crash(String),
    /// It ran out of time.
    #[error("no answer in time")]
    Timeout,
    /// It resigned.
    #[error("resigned")]
    Resign,
}

impl From<Failure> for Loss {
    fn from(f: Failure) -> Loss {
        match f {
            Failure::Illegal(m) => Loss::Illegal(m),
            Failure::Timeout => Loss::Timeout,
            Failure::Crash(m) => Loss::Crash(m),
        }
    }
}

/// How a game ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Ending {
    /// The rules decided.
    Rules(Status),
    /// `by` lost for `why`.
    Lost {
        /// Who lost.
        by: Player,
        /// Why.
        why: Loss,
    },
}

impl Ending {
    /// The final status: the rules' result, or a win for the opponent of the loser.
    pub fn status(&self) -> Status {
        match self {
            Ending::Rules(s) => *s,
            Ending::Lost { by, .. } => Status::Won(by.other()),
        }
    }
}

/// A finished game.
#[derive(Clone, Debug)]
pub struct Played<G> {
    /// Every move, the opening included, in the game's notation.
    pub moves: Vec<String>,
    /// The last position.
    pub end: G,
    /// How it ended.
    pub ending: Ending,
}

/// The two players of a game, first mover first.
pub type Seats<'a, G> = [&'a mut dyn Contestant<G>; 2];

/// Plays a game from `start`: the `opening` moves are forced, then the seats move in turn.
/// `seeds` seed each seat's game. `None` when `stop` was raised before the end.
pub fn play_game<G: Game>(
    start: &G,
    opening: &[Action],
    seats: Seats<'_, G>,
    seeds: [u64; 2],
    stop: &AtomicBool,
) -> Option<Played<G>> {
    let mut game = Played {
        moves: Vec::new(),
        end: start.clone(),
        ending: Ending::Rules(Status::Ongoing),
    };
    let ending = run(&mut game, opening, seats, seeds, stop)?;
    game.ending = ending;
    Some(game)
}

fn run<G: Game>(
    game: &mut Played<G>,
    opening: &[Action],
    mut seats: Seats<'_, G>,
    seeds: [u64; 2],
    stop: &AtomicBool,
) -> Option<Ending> {
    let lost = |by: Player, why: Loss| Some(Ending::Lost { by, why });
    for (seat, player) in [Player::First, Player::Second].into_iter().enumerate() {
        if let Err(f) = seats[seat].new_game(&game.end, seeds[seat]) {
            return lost(player, f.into());
        }
    }
    for &action in opening {
        if let Err((by, f)) = play(game, &mut seats, action) {
            return lost(by, f.into());
        }
    }
    turns(game, &mut seats, stop)
}

/// Plays `game` on from its last position, which both seats (first mover first) follow, until
/// the rules end it or a player loses; `None` when `stop` was raised before the end. A match
/// resumes a game so, say, for a Go engine to clean up the dead stones.
pub fn play_on<G: Game>(
    mut game: Played<G>,
    mut seats: Seats<'_, G>,
    stop: &AtomicBool,
) -> Option<Played<G>> {
    game.ending = turns(&mut game, &mut seats, stop)?;
    Some(game)
}

/// The players' turns until the end.
fn turns<G: Game>(
    game: &mut Played<G>,
    seats: &mut Seats<'_, G>,
    stop: &AtomicBool,
) -> Option<Ending> {
    let lost = |by: Player, why: Loss| Some(Ending::Lost { by, why });
    while !game.end.status().is_over() {
        if stop.load(Ordering::Relaxed) {
            return None;
        }
        let mover = game.end.to_move();
        let action = match seats[mover.index()].turn(&game.end) {
            Err(f) => return lost(mover, f.into()),
            Ok(Turn::Resign) => return lost(mover, Loss::Resign),
            Ok(Turn::Play(d)) => d.action,
        };
        if !game.end.is_legal(action) {
            return lost(mover, Loss::Illegal(game.end.action_name(action)));
        }
        if let Err((by, f)) = play(game, seats, action) {
            return lost(by, f.into());
        }
    }
    Some(Ending::Rules(game.end.status()))
}

/// Tells both seats about a legal `action`, then plays it.
fn play<G: Game>(
    game: &mut Played<G>,
    seats: &mut Seats<'_, G>,
    action: Action,
) -> Result<(), (Player, Failure)> {
    for (seat, player) in [Player::First, Player::Second].into_iter().enumerate() {
        seats[seat]
            .observe(&game.end, action)
            .map_err(|f| (player, f))?;
    }
    game.moves.push(game.end.action_name(action));
    game.end.play(action);
    Ok(())
}
