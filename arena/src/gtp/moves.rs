//! The server's moves: `play`, `genmove` and `undo`, the passes GTP's out-of-turn moves imply,
//! and replaying a game from its start.

use rzero_engine::{Action, Player};

use super::error::GtpError;
use super::server::{Answer, Server, Watch, color};
use crate::games::ArenaGame;
use crate::players::Turn;

impl<G: ArenaGame> Server<G> {
    /// Starts the game over from `start` and plays `moves` (each with whether it is an implied
    /// pass) again, telling the player.
    pub(super) fn replay(&mut self, start: G, moves: Vec<(Action, bool)>) -> Answer {
        self.start = start;
        self.new_game()?;
        for (action, implied) in moves {
            self.apply(action, implied)?;
        }
        Ok(String::new())
    }

    /// The pass, and the position after it, that lets `player` move now. GTP lets a controller
    /// play either colour at any time (handicap stones, set-up positions); that reads as a pass by
    /// the side to move, in games that have one. `None` when `player` is to move or the game is
    /// over; an error where no pass can make it `player`'s turn without ending the game.
    pub(super) fn pass_for(&self, player: Player) -> Result<Option<(Action, G)>, GtpError> {
        let game = self.current();
        if player == game.to_move() || game.status().is_over() {
            return Ok(None);
        }
        let pass = game.parse_action("pass").ok().filter(|&a| game.is_legal(a));
        let pass = pass.ok_or(GtpError::IllegalMove)?;
        let mut after = game.clone();
        after.play(pass);
        if after.status().is_over() {
            return Err(GtpError::IllegalMove);
        }
        Ok(Some((pass, after)))
    }

    pub(super) fn play(&mut self, color_text: Option<&str>, vertex: Option<&str>) -> Answer {
        let player = color(color_text)?;
        let pass = self.pass_for(player)?;
        let game = pass.as_ref().map_or(self.current(), |(_, after)| after);
        let vertex = vertex.ok_or(GtpError::InvalidCoordinate)?;
        let action = game
            .parse_action(vertex)
            .map_err(|_| GtpError::InvalidCoordinate)?;
        if !game.is_legal(action) {
            return Err(GtpError::IllegalMove);
        }
        if let Some((pass, _)) = pass {
            self.apply(pass, true)?;
        }
        self.apply(action, false)?;
        Ok(String::new())
    }

    /// Plays a legal action (`implied`: a pass made for an out-of-turn move) and tells the player.
    fn apply(&mut self, action: Action, implied: bool) -> Result<(), GtpError> {
        let mut next = self.current().clone();
        self.engine.observe(&next, action)?;
        next.play(action);
        self.positions.push(next);
        self.moves.push((action, implied));
        Ok(())
    }

    /// `genmove`, with the player's search watched by `watch` where it has one.
    pub(super) fn generate(
        &mut self,
        color_text: Option<&str>,
        watch: Option<Watch<'_, G>>,
    ) -> Answer {
        let player = color(color_text)?;
        if let Some((pass, _)) = self.pass_for(player)? {
            self.apply(pass, true)?;
        }
        let game = self.current().clone();
        if game.status().is_over() {
            return match game.rules_score() {
                Some(_) => Ok("pass".into()),
                None => Err(GtpError::GameOver),
            };
        }
        self.engine.set_move_time(self.clock.per_move(player));
        let watched = watch.and_then(|w| self.engine.turn_watched(&game, w));
        let turn = watched.unwrap_or_else(|| self.engine.turn(&game))?;
        let Turn::Play(decision) = turn else {
            return Ok("resign".into());
        };
        if !game.is_legal(decision.action) {
            return Err(GtpError::EngineIllegal);
        }
        self.apply(decision.action, false)?;
        self.moved = true;
        Ok(game.action_name(decision.action))
    }

    pub(super) fn undo(&mut self) -> Answer {
        if self.moves.is_empty() {
            return Err(GtpError::CannotUndo);
        }
        self.moves.pop();
        // A pass implied by an out-of-turn move goes with that move.
        let count = if self.moves.pop_if(|(_, implied)| *implied).is_some() {
            2
        } else {
            1
        };
        self.positions.truncate(self.positions.len() - count);
        self.engine.undo(count)?;
        Ok(String::new())
    }
}
