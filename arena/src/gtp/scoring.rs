//! Scoring a Go position for the controller: `final_score` and `final_status_list`, with the
//! dead stones judged by playouts or by the player's ownership head.

use super::error::GtpError;
use super::server::{Answer, Server};
use crate::games::{ArenaGame, ScoredEnd};

/// Where the owners that judge dead stones come from (GTP `final_score`, `final_status_list`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum DeadStones {
    /// Random playouts from the position (see `rzero_games::go::FinalStatus`).
    #[default]
    Playouts,
    /// The player's ownership head, where its network has one (playouts otherwise).
    Ownership,
}

impl<G: ArenaGame> Server<G> {
    /// The position's score and stone statuses as players count them: the dead judged by Monte
    /// Carlo ownership seeded by the server's seed, or by the player's ownership head under
    /// [`DeadStones::Ownership`] (asking again gives the same answer either way).
    pub(super) fn scored_end(&mut self) -> Result<ScoredEnd, GtpError> {
        let game = self.current().clone();
        let scored = game.scored_end(self.options.seed, self.first_player_owners(&game));
        scored.ok_or(GtpError::UnknownCommand)
    }

    /// The player's ownership head on `game`, each cell's owner for the first player, where
    /// the server judges dead stones by it.
    fn first_player_owners(&mut self, game: &G) -> Option<Vec<f32>> {
        if self.options.dead_stones != DeadStones::Ownership {
            return None;
        }
        let heads = self.engine.auxiliary_heads(std::slice::from_ref(game))?;
        let owners = heads.into_iter().next()?.ownership?;
        let sign = f32::from(game.to_move().sign());
        Some(owners.into_iter().map(|o| sign * o).collect())
    }

    /// `final_status_list dead|alive|seki`: the stones of that status, on one line.
    pub(super) fn final_status_list(&mut self, status: Option<&str>) -> Answer {
        let scored = self.scored_end()?;
        let stones = match status.map(str::to_ascii_lowercase).as_deref() {
            Some("dead") => scored.dead,
            Some("alive") => scored.alive,
            Some("seki") => scored.seki,
            _ => return Err(GtpError::Syntax),
        };
        Ok(stones.join(" "))
    }
}
