//! What every player is to a match, `play` and the GTP server: a [`Contestant`] taking
//! [`Turn`]s, or failing with a [`Failure`].
//!
//! Below [`crate::players`]'s builder and [`crate::gtp::client`], so both can use it.

use std::time::Duration;

use rzero_engine::bot::{BotError, Decision};
use rzero_engine::{Action, Game};

/// What a player does on its turn.
#[derive(Clone, Debug, PartialEq)]
pub enum Turn {
    /// Plays a move (checked for legality by the caller).
    Play(Decision),
    /// Gives the game up.
    Resign,
}

/// Why a player could not go on; it loses the game.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Failure {
    /// It sent a move that does not parse or is not legal.
    #[error("illegal move {0}")]
    Illegal(String),
    /// It did not answer in time.
    #[error("no answer in time")]
    Timeout,
    /// It failed otherwise (a crashed engine, closed input, a refused command).
    #[error("{0}")]
    Crash(String),
}

impl From<BotError> for Failure {
    fn from(e: BotError) -> Failure {
        Failure::Crash(e.to_string())
    }
}

/// Anything that takes part in games.
pub trait Contestant<G: Game> {
    /// Its name (the spec it was built from).
    fn name(&self) -> String;
    /// A new game starts from `start`; `seed` seeds this game's random choices.
    fn new_game(&mut self, start: &G, seed: u64) -> Result<(), Failure>;
    /// Its move in `game`.
    fn turn(&mut self, game: &G) -> Result<Turn, Failure>;
    /// `action` was played in `game` (by anyone, its own moves included).
    fn observe(&mut self, game: &G, action: Action) -> Result<(), Failure>;
    /// The last `plies` moves were taken back.
    fn undo(&mut self, plies: usize) -> Result<(), Failure>;
    /// What it would play in `game`, without changing the game it follows.
    fn hint(&mut self, game: &G) -> Result<Turn, Failure> {
        self.turn(game)
    }
    /// Thinking time per move from now on (GTP time control); `None` restores its own.
    fn set_move_time(&mut self, time: Option<Duration>) {
        let _ = time;
    }
}
