//! What sits at a board: a player that may also resign, fail, take moves back and start a new
//! seeded game.

use std::time::Duration;

use crate::bot::{Bot, BotError, Decision};
use crate::evaluators::AuxiliaryHeads;
use crate::game::{Action, Game};
use crate::search::Search;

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
    /// Its name.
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
    /// [`Contestant::turn`] with its search in view (see [`Bot::choose_watched`]); `None` for a
    /// player without a search tree.
    fn turn_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Turn, Failure>> {
        let _ = (game, go_on);
        None
    }
    /// The player's own count of the finished game `end`, as it writes a score (an external
    /// engine's GTP `final_score`, `B+3.5`), where it gives one.
    fn final_count(&mut self, end: &G) -> Option<String> {
        let _ = end;
        None
    }
    /// Cleans up for the rest of the game, where the player can: in Go, its moves then capture
    /// every stone it finds dead before it passes (KGS's cleanup phase, GTP
    /// `kgs-genmove_cleanup`), so that the rules' count, every stone alive, agrees with its own.
    /// Whether it does; `false`, changing nothing, for a player without such moves.
    fn clean_up(&mut self) -> bool {
        false
    }
    /// Searches `game` for what the search shows, without moving or counting it as a turn
    /// (analysis, and pondering on the opponent's time): the tree is kept for later turns.
    /// `None` for a player without a search tree.
    fn search_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<(), Failure>> {
        let _ = (game, go_on);
        None
    }
    /// Its network's auxiliary heads on each of `positions` ([`Bot::heads`]); `None` for a
    /// player without them.
    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        let _ = positions;
        None
    }
}

/// A [`Bot`] at the board as it is: it never resigns, a bot error is a crash, a new game or a
/// take-back resets it, and it keeps its own seed (a bot rebuilt per game for a seed is the
/// arena's `BotPlayer`).
pub struct BotSeat<'a, G: Game>(pub &'a mut dyn Bot<G>);

impl<G: Game> Contestant<G> for BotSeat<'_, G> {
    fn name(&self) -> String {
        self.0.name()
    }

    fn new_game(&mut self, _start: &G, _seed: u64) -> Result<(), Failure> {
        self.0.reset();
        Ok(())
    }

    fn turn(&mut self, game: &G) -> Result<Turn, Failure> {
        Ok(Turn::Play(self.0.choose(game)?))
    }

    fn observe(&mut self, game: &G, action: Action) -> Result<(), Failure> {
        self.0.observe(game, action);
        Ok(())
    }

    fn undo(&mut self, _plies: usize) -> Result<(), Failure> {
        self.0.reset();
        Ok(())
    }

    fn turn_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Turn, Failure>> {
        let chosen = self.0.choose_watched(game, go_on)?;
        Some(chosen.map(Turn::Play).map_err(Failure::from))
    }

    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        self.0.auxiliary_heads(positions)
    }
}
