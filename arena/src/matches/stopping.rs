//! The SPRT of a match: parsed from `--sprt elo0,elo1[,alpha,beta]`, fed the match's games
//! (by default pentanomially, a pair of games with one opening and swapped colours at a time).

use std::collections::HashMap;

use super::error::MatchError;
use crate::formats::records::GameRecord;
use crate::matches::schedule::pair_of;
use crate::statistics::sprt::{DEFAULT_ERROR_RATE, Sprt, SprtError, SprtStatus};

/// The test asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SprtOptions {
    /// Elo of H0.
    pub elo0: f64,
    /// Elo of H1.
    pub elo1: f64,
    /// False-positive rate.
    pub alpha: f64,
    /// False-negative rate.
    pub beta: f64,
    /// Feed single games (trinomial) instead of game pairs (pentanomial).
    pub per_game: bool,
}

impl SprtOptions {
    /// Parses `elo0,elo1` or `elo0,elo1,alpha,beta`.
    pub fn parse(text: &str, per_game: bool) -> Result<SprtOptions, MatchError> {
        let syntax = |why: String| MatchError::SprtSyntax {
            text: text.into(),
            why,
        };
        let numbers: Result<Vec<f64>, _> = text.split(',').map(|s| s.trim().parse()).collect();
        let numbers = numbers.map_err(|_| syntax("expected numbers".into()))?;
        let (elo0, elo1, alpha, beta) = match numbers[..] {
            [e0, e1] => (e0, e1, DEFAULT_ERROR_RATE, DEFAULT_ERROR_RATE),
            [e0, e1, a, b] => (e0, e1, a, b),
            _ => return Err(syntax("expected elo0,elo1[,alpha,beta]".into())),
        };
        let options = SprtOptions {
            elo0,
            elo1,
            alpha,
            beta,
            per_game,
        };
        Sprt::new(elo0, elo1, alpha, beta).map_err(|e| syntax(e.to_string()))?;
        Ok(options)
    }
}

/// Where the test ended up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SprtReport {
    /// Decision (or `Continue` when the game cap came first).
    pub status: SprtStatus,
    /// The log-likelihood ratio.
    pub llr: f64,
    /// Its `(lower, upper)` bounds.
    pub bounds: (f64, f64),
    /// Samples fed (games or game pairs).
    pub samples: u64,
    /// Whether the samples are single games.
    pub per_game: bool,
}

impl SprtReport {
    /// One line: the decision, the LLR and its bounds.
    pub fn line(&self) -> String {
        let verdict = match self.status {
            SprtStatus::AcceptH0 => "H0 accepted",
            SprtStatus::AcceptH1 => "H1 accepted",
            SprtStatus::Continue => "no decision (game cap reached)",
        };
        let unit = if self.per_game { "games" } else { "game pairs" };
        format!(
            "SPRT: {verdict}: LLR {:.3} in [{:.3}, {:.3}] after {} {unit}",
            self.llr, self.bounds.0, self.bounds.1, self.samples
        )
    }
}

/// The running test over the games of the first player against the second.
pub struct SprtState {
    test: Sprt,
    per_game: bool,
    pairings: usize,
    /// First halves of game pairs: the first player's score in the game already in.
    halves: HashMap<(u64, u64), f64>,
}

impl SprtState {
    /// A fresh test for a match with `pairings` pairings.
    pub fn new(options: &SprtOptions, pairings: usize) -> Result<SprtState, SprtError> {
        let o = options;
        let test = Sprt::new(o.elo0, o.elo1, o.alpha, o.beta)?;
        Ok(SprtState {
            test,
            per_game: o.per_game,
            pairings,
            halves: HashMap::new(),
        })
    }

    /// Counts one finished game (`player_a` is the tested player).
    pub fn add(&mut self, record: &GameRecord) -> Result<(), SprtError> {
        if self.per_game {
            return self.test.add_game(record.score_a);
        }
        let key = pair_of(record.game_index, self.pairings);
        match self.halves.remove(&key) {
            Some(first) => self.test.add_pair(first + record.score_a),
            None => {
                self.halves.insert(key, record.score_a);
                Ok(())
            }
        }
    }

    /// Whether H0 or H1 was accepted.
    pub fn decided(&self) -> bool {
        self.test.status() != SprtStatus::Continue
    }

    /// The current standing.
    pub fn report(&self) -> SprtReport {
        SprtReport {
            status: self.test.status(),
            llr: self.test.llr(),
            bounds: self.test.bounds(),
            samples: self.test.samples(),
            per_game: self.per_game,
        }
    }
}
