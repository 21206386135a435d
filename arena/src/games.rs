//! The games the arena knows, chosen at run time and dispatched to generic code.
//!
//! Everything that plays is written once, generic over [`ArenaGame`] (a [`Game`] plus the few
//! per-game facts matches need: its solver, GTP set-up, SGF), as a [`WithGame`] for every
//! `G: ArenaGame`; the games crate's [`GameChoice::run`] instantiates it for the chosen game, so
//! no code is copied per game.

use rzero_engine::Game;
use rzero_engine::bot::{Bot, MinimaxBot};
use rzero_games::connect4::Connect4;
use rzero_games::go::{Go, GoConfig, GoConfigError, PLAYOUTS};
use rzero_games::tictactoe::TicTacToe;
use rzero_games::{GameKind, UnknownGame};

pub use rzero_games::{GameChoice, WithGame};

use crate::formats::records::{EndReason, GameRecord, Outcome, Side};
use crate::formats::sgf::{GoGame, SgfError, write_go};
use crate::players::solver::Connect4Solver;

/// Why a game cannot be set up as asked.
#[derive(Debug, thiserror::Error)]
pub enum GameError {
    /// A name that is no game's.
    #[error(transparent)]
    Unknown(#[from] UnknownGame),
    /// Another board size for a game with one size.
    #[error("{game} is played on size {size} only")]
    FixedSize {
        /// The game's name.
        game: String,
        /// Its only size.
        size: usize,
    },
    /// Komi for a game without it.
    #[error("{0} has no komi")]
    NoKomi(String),
    /// A Go configuration out of range.
    #[error(transparent)]
    Go(#[from] GoConfigError),
    /// A stored configuration that does not parse.
    #[error("bad {game} configuration {config}: {source}")]
    Config {
        /// The game's name.
        game: String,
        /// The configuration as stored.
        config: serde_json::Value,
        /// Why it does not parse.
        source: serde_json::Error,
    },
    /// A perfect player asked of a game that has none.
    #[error("there is no solver for {0}")]
    NoSolver(&'static str),
}

/// A game the arena can play, with what matches need beyond the [`Game`] trait.
pub trait ArenaGame: Game {
    /// The perfect player, seeded to choose among equally good moves; an error where the game
    /// has none.
    fn solver_bot(seed: u64) -> Result<Box<dyn Bot<Self>>, GameError>;

    /// The board size of a game with handicap stones and SGF records (Go); `None` elsewhere.
    fn go_size(&self) -> Option<usize> {
        None
    }

    /// The game from `self` (its start) through `moves` (GTP vertices) as SGF, with `result`
    /// (`?` while it goes on); `None` for games without SGF.
    fn moves_sgf(&self, moves: &[String], result: &str) -> Option<Result<String, SgfError>> {
        let _ = (moves, result);
        None
    }

    /// The GTP commands that set an external engine up for a game from `start`.
    fn gtp_setup(start: &Self) -> Vec<String> {
        let _ = start;
        vec!["clear_board".into()]
    }

    /// The start position on a board of `size` (GTP `boardsize`), or why not.
    fn resized(start: &Self, size: usize) -> Result<Self, GameError>;

    /// The start position with `komi`; `None` for games without komi (GTP `komi` is ignored).
    fn with_komi(start: &Self, komi: f32) -> Option<Self> {
        let _ = (start, komi);
        None
    }

    /// The komi `config` plays at; `None` for games without komi.
    fn config_komi(config: &Self::Config) -> Option<f32> {
        let _ = config;
        None
    }

    /// The rules' count of the position (`B+3.5`: Go's Tromp-Taylor area with komi, every
    /// stone alive), for games that are scored.
    fn rules_score(&self) -> Option<String> {
        None
    }

    /// The score as players count it (GTP `final_score`), dead stones taken off, and the
    /// dead, alive and seki stones (GTP `final_status_list`), for games that are scored that
    /// way. The dead are judged from `ownership`, each cell's final owner for the first player
    /// (a network's ownership head), or without it from Monte Carlo ownership seeded by `seed`
    /// (see `rzero_games::go::FinalStatus`).
    fn scored_end(&self, seed: u64, ownership: Option<Vec<f32>>) -> Option<ScoredEnd> {
        let _ = (seed, ownership);
        None
    }

    /// Whether the players ended the game by passing (Go: twice in a row), so that play may
    /// resume before the passes for an engine to clean up (see `matches::worker`).
    fn passed_out(&self) -> bool {
        false
    }

    /// Whether the side to move should play `action` only when every other move loses (Go:
    /// filling its own true eye); search players avoid such moves.
    fn avoided(&self, action: rzero_engine::Action) -> bool {
        let _ = action;
        false
    }

    /// Whether a random opening may use `action` here (Go keeps passes out of openings).
    fn opening_move_ok(&self, action: rzero_engine::Action) -> bool {
        let _ = action;
        true
    }

    /// The finished game `record`, ending in `self`, as SGF, for games that have an SGF form.
    fn sgf(&self, record: &GameRecord) -> Option<Result<String, SgfError>> {
        let _ = record;
        None
    }
}

/// The fixed board size of a game without sizes, checked for GTP `boardsize`.
fn only_size<G: Game>(start: &G, size: usize, fixed: usize) -> Result<G, GameError> {
    if size == fixed {
        Ok(start.clone())
    } else {
        Err(GameError::FixedSize {
            game: G::NAME.into(),
            size: fixed,
        })
    }
}

impl ArenaGame for TicTacToe {
    fn solver_bot(seed: u64) -> Result<Box<dyn Bot<Self>>, GameError> {
        Ok(Box::new(MinimaxBot::new(Some(seed))))
    }

    fn resized(start: &Self, size: usize) -> Result<Self, GameError> {
        only_size(start, size, 3)
    }
}

impl ArenaGame for Connect4 {
    fn solver_bot(seed: u64) -> Result<Box<dyn Bot<Self>>, GameError> {
        Ok(Box::new(Connect4Solver::new(seed)))
    }

    fn resized(start: &Self, size: usize) -> Result<Self, GameError> {
        only_size(start, size, 7)
    }
}

impl ArenaGame for Go {
    fn solver_bot(_seed: u64) -> Result<Box<dyn Bot<Self>>, GameError> {
        Err(GameError::NoSolver("Go"))
    }

    fn gtp_setup(start: &Self) -> Vec<String> {
        let c = start.config();
        vec![
            format!("boardsize {}", c.size),
            "clear_board".into(),
            format!("komi {}", c.komi),
        ]
    }

    fn resized(start: &Self, size: usize) -> Result<Self, GameError> {
        let config = GoConfig {
            size,
            ..*start.config()
        };
        Ok(Go::try_new(config)?)
    }

    fn with_komi(start: &Self, komi: f32) -> Option<Self> {
        let config = GoConfig {
            komi,
            ..*start.config()
        };
        Go::try_new(config).ok()
    }

    fn config_komi(config: &GoConfig) -> Option<f32> {
        Some(config.komi)
    }

    fn rules_score(&self) -> Option<String> {
        Some(score_text(self.score()))
    }

    fn scored_end(&self, seed: u64, ownership: Option<Vec<f32>>) -> Option<ScoredEnd> {
        let status = match ownership {
            Some(owners) if owners.len() == self.pass_action() => self.status_from(owners),
            _ => self.estimate_end(PLAYOUTS, seed),
        };
        let vertices = |actions: Vec<usize>| actions.into_iter().map(|a| self.action_name(a));
        Some(ScoredEnd {
            score: score_text(status.score),
            alive: vertices(status.alive(self)).collect(),
            dead: vertices(status.dead).collect(),
            seki: vertices(status.seki).collect(),
        })
    }

    fn opening_move_ok(&self, action: rzero_engine::Action) -> bool {
        action != self.pass_action()
    }

    fn avoided(&self, action: rzero_engine::Action) -> bool {
        self.fills_own_eye(action)
    }

    fn passed_out(&self) -> bool {
        self.passes_in_a_row() >= 2
    }

    fn sgf(&self, record: &GameRecord) -> Option<Result<String, SgfError>> {
        let (black, white) = match record.first_mover {
            Side::A => (&record.player_a, &record.player_b),
            Side::B => (&record.player_b, &record.player_a),
        };
        let result = sgf_result(self, record);
        Some(go_sgf(
            self.config(),
            [black.as_str(), white.as_str()],
            &result,
            &record.moves,
        ))
    }

    fn go_size(&self) -> Option<usize> {
        Some(self.size())
    }

    fn moves_sgf(&self, moves: &[String], result: &str) -> Option<Result<String, SgfError>> {
        Some(go_sgf(self.config(), ["", ""], result, moves))
    }
}

/// A Go game under `config` as SGF: `players` black and white, `result`, `moves`.
fn go_sgf(
    config: &GoConfig,
    [black, white]: [&str; 2],
    result: &str,
    moves: &[String],
) -> Result<String, SgfError> {
    write_go(&GoGame {
        size: config.size,
        komi: f64::from(config.komi),
        rules: if config.superko {
            "Tromp-Taylor"
        } else {
            "Tromp-Taylor, simple ko"
        },
        black,
        white,
        result,
        moves,
    })
}

/// A scored end of a game as players count it: the score and each stone's status (vertices).
#[derive(Clone, Debug, PartialEq)]
pub struct ScoredEnd {
    /// `B+3.5`, `W+0.5` or `0`.
    pub score: String,
    /// Stones that live (not in seki).
    pub alive: Vec<String>,
    /// Stones that are dead.
    pub dead: Vec<String>,
    /// Stones that live in seki.
    pub seki: Vec<String>,
}

/// `B+3.5`, `W+0.5` or `0` for a Black-minus-White score.
fn score_text(score: f32) -> String {
    match score {
        s if s > 0.0 => format!("B+{s}"),
        s if s < 0.0 => format!("W+{}", -s),
        _ => "0".into(),
    }
}

/// The SGF `RE` value: the score for a game played out, else the winner and why.
fn sgf_result(end: &Go, record: &GameRecord) -> String {
    let winner = match record.outcome {
        Outcome::FirstMoverWin => "B",
        Outcome::SecondMoverWin => "W",
        Outcome::Draw => return "0".into(),
    };
    match record.reason {
        EndReason::Normal | EndReason::MoveLimit => score_text(end.score()),
        EndReason::Resignation { .. } => format!("{winner}+R"),
        EndReason::Time { .. } => format!("{winner}+T"),
        _ => format!("{winner}+F"),
    }
}

/// The game `kind`, with `size` and `komi` where it has them.
pub fn choose(
    kind: GameKind,
    size: Option<usize>,
    komi: Option<f32>,
) -> Result<GameChoice, GameError> {
    let fixed = |n: usize| match (size, komi) {
        (Some(s), _) if s != n => Err(GameError::FixedSize {
            game: kind.name().into(),
            size: n,
        }),
        (_, Some(_)) => Err(GameError::NoKomi(kind.name().into())),
        _ => Ok(GoConfig::default()),
    };
    let go = match kind {
        GameKind::TicTacToe => fixed(3)?,
        GameKind::Connect4 => fixed(7)?,
        GameKind::Go => {
            let mut config = GoConfig::with_size(size.unwrap_or(9));
            if let Some(k) = komi {
                config.komi = k;
            }
            config
        }
    };
    Ok(GameChoice::new(kind, go)?)
}

/// The game `name` with the configuration stored in a checkpoint (`Game::Config` as JSON).
pub fn from_config(name: &str, config: &serde_json::Value) -> Result<GameChoice, GameError> {
    match name.parse()? {
        GameKind::Go => {
            let go =
                serde_json::from_value(config.clone()).map_err(|source| GameError::Config {
                    game: name.into(),
                    config: config.clone(),
                    source,
                })?;
            Ok(GameChoice::new(GameKind::Go, go)?)
        }
        kind => choose(kind, None, None),
    }
}
