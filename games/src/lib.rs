//! rzero-games: the games rzero plays, each behind the engine's [`rzero_engine::Game`] trait;
//! [`GameKind`], which names one of them on command lines and in files; and [`GameChoice`], a
//! game chosen at run time, which runs code generic over the game ([`WithGame`]) on it.

mod choice;
pub mod connect4;
pub mod go;
pub mod tictactoe;

use std::fmt;
use std::str::FromStr;

use rzero_engine::Game;
use serde::{Deserialize, Serialize};

pub use choice::{GameChoice, WithAnyGame, WithGame};

/// The games, by the name command lines, configurations and checkpoints use ([`Game::NAME`]).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GameKind {
    /// Tic-tac-toe, 3x3.
    TicTacToe,
    /// Connect-four, 7 columns x 6 rows.
    Connect4,
    /// Go on a square board.
    Go,
}

impl GameKind {
    /// Every game, in this order.
    pub const ALL: [GameKind; 3] = [GameKind::TicTacToe, GameKind::Connect4, GameKind::Go];

    /// Its name, the game's [`Game::NAME`].
    pub fn name(self) -> &'static str {
        match self {
            GameKind::TicTacToe => tictactoe::TicTacToe::NAME,
            GameKind::Connect4 => connect4::Connect4::NAME,
            GameKind::Go => go::Go::NAME,
        }
    }
}

impl fmt::Display for GameKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is no game's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown game `{0}`, expected tictactoe, connect4 or go")]
pub struct UnknownGame(pub String);

impl FromStr for GameKind {
    type Err = UnknownGame;

    fn from_str(s: &str) -> Result<Self, UnknownGame> {
        GameKind::ALL
            .into_iter()
            .find(|g| g.name() == s)
            .ok_or_else(|| UnknownGame(s.to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::GameKind;

    #[test]
    fn names_round_trip_and_match_serde() {
        for kind in GameKind::ALL {
            assert_eq!(kind.name().parse::<GameKind>(), Ok(kind));
            let json = serde_json::to_string(&kind).unwrap();
            assert_eq!(json, format!("\"{}\"", kind.name()));
        }
        let err = "chess".parse::<GameKind>().unwrap_err();
        assert_eq!(
            err.to_string(),
            "unknown game `chess`, expected tictactoe, connect4 or go"
        );
    }
}
