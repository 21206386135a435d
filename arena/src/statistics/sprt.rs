//! Sequential probability ratio test on Elo, as fishtest and cutechess run it.
//!
//! H0: the true (logistic) Elo difference is `elo0`; H1: it is `elo1`. With error rates `alpha`
//! (accepting H1 when H0 holds) and `beta` (accepting H0 when H1 holds), the test stops once the
//! log-likelihood ratio leaves `[ln(beta/(1-alpha)), ln((1-beta)/alpha)]`.
//!
//! The LLR is the generalized-SPRT normal approximation: with `N` samples (games, or game pairs
//! with the same opening and swapped colours), their empirical mean score per game `m` and
//! population variance `v` (pairs score `points/2`), and `s = expected_score(elo)`,
//!
//! `LLR = N (s1 - s0) (2m - s0 - s1) / (2v)`,
//!
//! the log ratio of two normal likelihoods with means `s1` and `s0` and the observed variance.
//! While `v = 0` (fewer than two distinct results) the LLR is 0: the data say nothing about the
//! spread yet, so a run of identical results never stops the test on its own.

use crate::statistics::elo::expected_score;

/// Default `alpha` and `beta`.
pub const DEFAULT_ERROR_RATE: f64 = 0.05;

/// Scores of a single game (loss, draw, win).
const GAME_SCORES: [f64; 3] = [0.0, 0.5, 1.0];
/// Points of a game pair (0 to 2 by halves).
const PAIR_POINTS: [f64; 5] = [0.0, 0.5, 1.0, 1.5, 2.0];

/// Where the test stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SprtStatus {
    /// Neither bound reached yet.
    Continue,
    /// The LLR reached the lower bound: no gain of `elo1`.
    AcceptH0,
    /// The LLR reached the upper bound: no loss to `elo0`.
    AcceptH1,
}

/// Why a test could not be set up or fed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SprtError {
    /// The hypotheses are not two finite Elo values with `elo0 < elo1`.
    #[error("need finite elo0 < elo1, got {0} and {1}")]
    BadHypotheses(f64, f64),
    /// The error rates are not in (0, 1) with `alpha + beta < 1`.
    #[error("need 0 < alpha, beta and alpha + beta < 1, got {0} and {1}")]
    BadErrorRates(f64, f64),
    /// A game score other than 0, 0.5 or 1.
    #[error("a game scores 0, 0.5 or 1, got {0}")]
    BadGameScore(f64),
    /// Game-pair points other than 0, 0.5, 1, 1.5 or 2.
    #[error("a game pair scores 0, 0.5, 1, 1.5 or 2 points, got {0}")]
    BadPairPoints(f64),
    /// Single games and game pairs fed to one test.
    #[error("a test takes either single games or game pairs, not both")]
    MixedSamples,
}

/// Counts of each possible result, per game or per game pair.
#[derive(Clone, Debug, PartialEq)]
enum Samples {
    Empty,
    Games([u64; 3]),
    Pairs([u64; 5]),
}

/// A running sequential test; feed it results and read [`Sprt::status`].
#[derive(Clone, Debug, PartialEq)]
pub struct Sprt {
    elo0: f64,
    elo1: f64,
    lower: f64,
    upper: f64,
    samples: Samples,
}

impl Sprt {
    /// A test of H0: `elo0` against H1: `elo1` with error rates `alpha` and `beta`.
    pub fn new(elo0: f64, elo1: f64, alpha: f64, beta: f64) -> Result<Self, SprtError> {
        if !(elo0.is_finite() && elo1.is_finite() && elo0 < elo1) {
            return Err(SprtError::BadHypotheses(elo0, elo1));
        }
        if !(alpha > 0.0 && beta > 0.0 && alpha + beta < 1.0) {
            return Err(SprtError::BadErrorRates(alpha, beta));
        }
        let lower = (beta / (1.0 - alpha)).ln();
        let upper = ((1.0 - beta) / alpha).ln();
        Ok(Self {
            elo0,
            elo1,
            lower,
            upper,
            samples: Samples::Empty,
        })
    }

    /// Records one game's score (0, 0.5 or 1) for the tested player.
    pub fn add_game(&mut self, score: f64) -> Result<(), SprtError> {
        let k = bin(&GAME_SCORES, score).ok_or(SprtError::BadGameScore(score))?;
        self.count(false, k)
    }

    /// Records one game pair's points (0 to 2 by halves) for the tested player.
    pub fn add_pair(&mut self, points: f64) -> Result<(), SprtError> {
        let k = bin(&PAIR_POINTS, points).ok_or(SprtError::BadPairPoints(points))?;
        self.count(true, k)
    }

    /// Counts result `k` of a game (`pair` false) or a game pair (`pair` true).
    fn count(&mut self, pair: bool, k: usize) -> Result<(), SprtError> {
        if self.samples == Samples::Empty {
            self.samples = if pair {
                Samples::Pairs([0; 5])
            } else {
                Samples::Games([0; 3])
            };
        }
        match (&mut self.samples, pair) {
            (Samples::Games(c), false) => c[k] += 1,
            (Samples::Pairs(c), true) => c[k] += 1,
            _ => return Err(SprtError::MixedSamples),
        }
        Ok(())
    }

    /// Games or game pairs recorded so far.
    pub fn samples(&self) -> u64 {
        match &self.samples {
            Samples::Empty => 0,
            Samples::Games(c) => c.iter().sum(),
            Samples::Pairs(c) => c.iter().sum(),
        }
    }

    /// The log-likelihood ratio of H1 to H0 so far (see the module docs).
    pub fn llr(&self) -> f64 {
        let (n, mean, var) = match &self.samples {
            Samples::Empty => return 0.0,
            Samples::Games(c) => moments(c, &GAME_SCORES, 1.0),
            Samples::Pairs(c) => moments(c, &PAIR_POINTS, 0.5),
        };
        if var <= 0.0 {
            return 0.0;
        }
        let (s0, s1) = (expected_score(self.elo0), expected_score(self.elo1));
        n * (s1 - s0) * (2.0 * mean - s0 - s1) / (2.0 * var)
    }

    /// The `(lower, upper)` LLR bounds.
    pub fn bounds(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// Whether the test has decided.
    pub fn status(&self) -> SprtStatus {
        let llr = self.llr();
        if llr >= self.upper {
            SprtStatus::AcceptH1
        } else if llr <= self.lower {
            SprtStatus::AcceptH0
        } else {
            SprtStatus::Continue
        }
    }
}

/// The index of `value` among `values` (exact: results are multiples of 0.5).
fn bin(values: &[f64], value: f64) -> Option<usize> {
    values.iter().position(|&v| v == value)
}

/// Sample count, mean and population variance of `values[k] * scale` seen `counts[k]` times.
fn moments(counts: &[u64], values: &[f64], scale: f64) -> (f64, f64, f64) {
    let n: f64 = counts.iter().map(|&c| c as f64).sum();
    let weighted = |f: &dyn Fn(f64) -> f64| -> f64 {
        counts
            .iter()
            .zip(values)
            .map(|(&c, &v)| c as f64 * f(v * scale))
            .sum::<f64>()
            / n
    };
    let mean = weighted(&|x| x);
    let var = weighted(&|x| (x - mean) * (x - mean));
    (n, mean, var)
}
