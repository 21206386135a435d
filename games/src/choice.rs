//! The game chosen at run time, and the one dispatch from it to code generic over the game.
//!
//! Code written once over a [`Game`] type implements [`WithGame`] for every game its crate's
//! bounds admit (`impl<G: MyBounds> WithGame<G> for MyTask`); [`GameChoice::run`] runs it on
//! the chosen game's concrete type. So the match over the games is written here only, and each
//! crate keeps just its own bounds (self-play's `Oracle`, the arena's `ArenaGame`).

use rzero_engine::Game;

use crate::GameKind;
use crate::connect4::Connect4;
use crate::go::{Go, GoConfig, GoConfigError};
use crate::tictactoe::TicTacToe;

/// Code generic over the game, run by [`GameChoice::run`] from the chosen game's start.
pub trait WithGame<G: Game> {
    /// What the code returns, the same for every game.
    type Output;
    /// Runs from the start position `start`.
    fn run(self, start: G) -> Self::Output;
}

/// [`WithGame`] for every game, each returning `O`: what [`GameChoice::run`] asks.
pub trait WithAnyGame<O>:
    WithGame<TicTacToe, Output = O> + WithGame<Connect4, Output = O> + WithGame<Go, Output = O>
{
}

impl<O, V> WithAnyGame<O> for V where
    V: WithGame<TicTacToe, Output = O> + WithGame<Connect4, Output = O> + WithGame<Go, Output = O>
{
}

/// A game with its configuration, as a command line or a file chose it.
#[derive(Clone, Debug, PartialEq)]
pub enum GameChoice {
    /// Tic-tac-toe.
    TicTacToe,
    /// Connect-four.
    Connect4,
    /// Go with its configuration.
    Go(GoConfig),
}

impl GameChoice {
    /// The game `kind`; `go` configures Go (and must be valid then), the other games ignore it.
    pub fn new(kind: GameKind, go: GoConfig) -> Result<GameChoice, GoConfigError> {
        Ok(match kind {
            GameKind::TicTacToe => GameChoice::TicTacToe,
            GameKind::Connect4 => GameChoice::Connect4,
            GameKind::Go => {
                go.validate()?;
                GameChoice::Go(go)
            }
        })
    }

    /// Which game this is.
    pub fn kind(&self) -> GameKind {
        match self {
            GameChoice::TicTacToe => GameKind::TicTacToe,
            GameChoice::Connect4 => GameKind::Connect4,
            GameChoice::Go(_) => GameKind::Go,
        }
    }

    /// The game's name.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }

    /// The board side: the Go board's, 3 for tic-tac-toe, 7 (columns) for connect-four.
    pub fn size(&self) -> usize {
        match self {
            GameChoice::TicTacToe => 3,
            GameChoice::Connect4 => 7,
            GameChoice::Go(config) => config.size,
        }
    }

    /// Runs `code` from this game's start position.
    pub fn run<O>(&self, code: impl WithAnyGame<O>) -> O {
        match self {
            GameChoice::TicTacToe => WithGame::<TicTacToe>::run(code, TicTacToe::default()),
            GameChoice::Connect4 => WithGame::<Connect4>::run(code, Connect4::default()),
            GameChoice::Go(config) => WithGame::<Go>::run(code, Go::new(*config)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The name and board side of the game it runs on.
    struct Describe;

    impl<G: Game> WithGame<G> for Describe {
        type Output = (&'static str, usize);

        fn run(self, start: G) -> Self::Output {
            (G::NAME, start.shape().width)
        }
    }

    #[test]
    fn each_choice_runs_on_its_own_game() {
        for kind in GameKind::ALL {
            let choice = GameChoice::new(kind, GoConfig::with_size(7)).unwrap();
            assert_eq!(choice.kind(), kind);
            assert_eq!(choice.run(Describe), (kind.name(), choice.size()));
        }
        let bad = GameChoice::new(GameKind::Go, GoConfig::with_size(1));
        assert_eq!(bad, Err(GoConfigError::Size(1)));
        assert!(GameChoice::new(GameKind::Connect4, GoConfig::with_size(1)).is_ok());
    }
}
