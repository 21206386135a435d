//! Elo ratings by maximum likelihood, Ordo-style.
//!
//! Model: `P(i scores against j) = 1 / (1 + 10^((r_j - r_i) / 400))`, a draw counting as half a
//! win and half a loss. The ratings maximize the likelihood of all the results (Newton's method)
//! with one anchor player fixed at 0. Errors come from the observed Fisher information: the
//! covariance is the inverse of minus the Hessian of the log-likelihood, anchor fixed, so a
//! player's interval is relative to the anchor (whose own interval is 0).
//!
//! Prior: if some group of players only won (or only lost) against everyone else, the maximum is
//! at infinity. Only then, every non-anchor player gets [`EloOptions::prior_draws`] virtual draws
//! against the anchor (like BayesElo's prior of virtual draws, but only when needed, so results
//! whose maximum exists are rated exactly). [`Ratings::prior_applied`] says when that happened.

use std::collections::HashMap;
use std::f64::consts::LN_10;

use crate::statistics::linalg::Matrix;
use crate::statistics::mle::{Pairing, maximize, mle_exists};
use crate::statistics::normal::normal_cdf;

/// Elo points per natural-logit unit: `400 / ln 10`.
const ELO_PER_LOGIT: f64 = 400.0 / LN_10;
/// Two-sided 95% normal quantile.
const Z95: f64 = 1.959_963_984_540_054;

/// The expected score of a player rated `elo` above the opponent.
pub fn expected_score(elo: f64) -> f64 {
    1.0 / (1.0 + 10f64.powf(-elo / 400.0))
}

/// The Elo difference whose expected score is `score` (infinite at 0 and 1).
pub fn elo_from_score(score: f64) -> f64 {
    400.0 * (score / (1.0 - score)).log10()
}

/// The games between two players, from `a`'s point of view.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PairResult {
    /// First player.
    pub a: String,
    /// Second player.
    pub b: String,
    /// Games `a` won.
    pub a_wins: u64,
    /// Drawn games.
    pub draws: u64,
    /// Games `a` lost.
    pub a_losses: u64,
}

/// How to fit.
#[derive(Clone, Debug, PartialEq)]
pub struct EloOptions {
    /// The player rated 0; `None` means the first player listed.
    pub anchor: Option<String>,
    /// Virtual draws of each player against the anchor, added only when the maximum-likelihood
    /// ratings would be infinite. Default 1; 0 makes such results an error instead.
    pub prior_draws: f64,
}

impl Default for EloOptions {
    fn default() -> Self {
        Self {
            anchor: None,
            prior_draws: 1.0,
        }
    }
}

/// Why results could not be rated.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum EloError {
    /// Nothing to rate.
    #[error("no games to rate")]
    NoGames,
    /// A result pairs a player with itself.
    #[error("player {0:?} is paired with itself")]
    SelfPairing(String),
    /// A listed player has no games.
    #[error("player {0:?} has no games")]
    PlayerWithoutGames(String),
    /// The anchor is not among the players.
    #[error("anchor {0:?} is not among the players")]
    UnknownAnchor(String),
    /// The prior is negative or not finite.
    #[error("prior_draws must be a finite number >= 0, got {0}")]
    BadPrior(f64),
    /// Some ratings are unbounded and no prior was allowed.
    #[error("ratings are unbounded (some players only won or only lost) and prior_draws is 0")]
    Unbounded,
    /// Newton's method did not converge.
    #[error("the rating fit did not converge")]
    NoConvergence,
    /// A line of a results CSV is malformed.
    #[error("line {line}: {message}")]
    Csv {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// One player's rating and record.
#[derive(Clone, Debug, PartialEq)]
pub struct PlayerRating {
    /// Player name.
    pub name: String,
    /// Rating relative to the anchor.
    pub elo: f64,
    /// Half-width of the 95% confidence interval (1.96 standard errors), relative to the anchor.
    pub ci95: f64,
    /// Games won.
    pub wins: u64,
    /// Games drawn.
    pub draws: u64,
    /// Games lost.
    pub losses: u64,
}

impl PlayerRating {
    /// Games played (virtual prior draws excluded).
    pub fn games(&self) -> u64 {
        self.wins + self.draws + self.losses
    }

    /// Points per game, a draw counting half.
    pub fn score(&self) -> f64 {
        (self.wins as f64 + 0.5 * self.draws as f64) / self.games() as f64
    }
}

/// The fitted ratings, players in order of first appearance.
#[derive(Clone, Debug)]
pub struct Ratings {
    players: Vec<PlayerRating>,
    /// Covariance of the ratings in Elo^2.
    cov: Matrix,
    anchor: usize,
    prior_applied: bool,
}

impl Ratings {
    /// The players, in order of first appearance in the results.
    pub fn players(&self) -> &[PlayerRating] {
        &self.players
    }

    /// The player called `name`.
    pub fn get(&self, name: &str) -> Option<&PlayerRating> {
        self.players.iter().find(|p| p.name == name)
    }

    /// Index (into [`Ratings::players`]) of the anchor.
    pub fn anchor(&self) -> usize {
        self.anchor
    }

    /// Whether the virtual-draw prior was needed (see the module docs).
    pub fn prior_applied(&self) -> bool {
        self.prior_applied
    }

    /// Indices of the players from the highest rating to the lowest.
    pub fn ranking(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.players.len()).collect();
        order.sort_by(|&i, &j| self.players[j].elo.total_cmp(&self.players[i].elo));
        order
    }

    /// Likelihood of superiority: the probability that player `i` is truly stronger than player
    /// `j`, from the normal approximation of their rating difference. Indices are those of
    /// [`Ratings::players`]; panics if one is out of range.
    pub fn los(&self, i: usize, j: usize) -> f64 {
        let diff = self.players[i].elo - self.players[j].elo;
        let var = self.cov.get(i, i) + self.cov.get(j, j) - 2.0 * self.cov.get(i, j);
        if var <= 0.0 {
            return if diff > 0.0 {
                1.0
            } else if diff < 0.0 {
                0.0
            } else {
                0.5
            };
        }
        normal_cdf(diff / var.sqrt())
    }
}

/// Fits ratings to the results (any number of players; several entries for one pair add up).
pub fn fit_ratings(results: &[PairResult], options: &EloOptions) -> Result<Ratings, EloError> {
    if !(options.prior_draws.is_finite() && options.prior_draws >= 0.0) {
        return Err(EloError::BadPrior(options.prior_draws));
    }
    let (mut players, mut pairings) = collect(results)?;
    let anchor = match &options.anchor {
        None => 0,
        Some(name) => players
            .iter()
            .position(|p| &p.name == name)
            .ok_or_else(|| EloError::UnknownAnchor(name.clone()))?,
    };
    let n = players.len();
    let prior_applied = !mle_exists(n, &pairings);
    if prior_applied {
        if options.prior_draws == 0.0 {
            return Err(EloError::Unbounded);
        }
        let d = options.prior_draws;
        pairings.extend((0..n).filter(|&i| i != anchor).map(|i| Pairing {
            a: i,
            b: anchor,
            games: d,
            score_a: d / 2.0,
        }));
    }
    let fit = maximize(n, anchor, &pairings).ok_or(EloError::NoConvergence)?;
    let mut cov = fit.cov;
    cov.data
        .iter_mut()
        .for_each(|v| *v *= ELO_PER_LOGIT * ELO_PER_LOGIT);
    for (i, p) in players.iter_mut().enumerate() {
        p.elo = fit.x[i] * ELO_PER_LOGIT;
        p.ci95 = Z95 * cov.get(i, i).max(0.0).sqrt();
    }
    Ok(Ratings {
        players,
        cov,
        anchor,
        prior_applied,
    })
}

/// Players (with their records, ratings unset) and pairings from the results.
fn collect(results: &[PairResult]) -> Result<(Vec<PlayerRating>, Vec<Pairing>), EloError> {
    let mut index = HashMap::new();
    let mut players: Vec<PlayerRating> = Vec::new();
    let mut pairings = Vec::new();
    for r in results {
        if r.a == r.b {
            return Err(EloError::SelfPairing(r.a.clone()));
        }
        let mut slot = |name: &str| {
            *index.entry(name.to_string()).or_insert_with(|| {
                players.push(unrated(name));
                players.len() - 1
            })
        };
        let (a, b) = (slot(&r.a), slot(&r.b));
        add_record(&mut players[a], r.a_wins, r.draws, r.a_losses);
        add_record(&mut players[b], r.a_losses, r.draws, r.a_wins);
        let games = (r.a_wins + r.draws + r.a_losses) as f64;
        let score_a = r.a_wins as f64 + 0.5 * r.draws as f64;
        if games > 0.0 {
            pairings.push(Pairing {
                a,
                b,
                games,
                score_a,
            });
        }
    }
    if players.is_empty() || pairings.is_empty() {
        return Err(EloError::NoGames);
    }
    if let Some(p) = players.iter().find(|p| p.games() == 0) {
        return Err(EloError::PlayerWithoutGames(p.name.clone()));
    }
    Ok((players, pairings))
}

fn unrated(name: &str) -> PlayerRating {
    PlayerRating {
        name: name.to_string(),
        elo: 0.0,
        ci95: 0.0,
        wins: 0,
        draws: 0,
        losses: 0,
    }
}

fn add_record(p: &mut PlayerRating, wins: u64, draws: u64, losses: u64) {
    p.wins += wins;
    p.draws += draws;
    p.losses += losses;
}

/// Parses `player_a,player_b,a_wins,draws,a_losses` lines; blank lines, `#` comments and a
/// header line starting `player_a,` are skipped.
pub fn parse_pairwise_csv(text: &str) -> Result<Vec<PairResult>, EloError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || line.starts_with("player_a,") {
            continue;
        }
        let csv = |message: String| EloError::Csv {
            line: i + 1,
            message,
        };
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let [a, b, w, d, l] = fields[..] else {
            return Err(csv(format!(
                "expected 5 comma-separated fields, got {}",
                fields.len()
            )));
        };
        let count = |s: &str| {
            s.parse::<u64>()
                .map_err(|_| csv(format!("{s:?} is not a count")))
        };
        out.push(PairResult {
            a: a.to_string(),
            b: b.to_string(),
            a_wins: count(w)?,
            draws: count(d)?,
            a_losses: count(l)?,
        });
    }
    Ok(out)
}
