//! Maximum likelihood of the Bradley-Terry (logistic) model by damped Newton's method.
//!
//! Ratings here are in natural units: `P(a scores against b) = sigmoid(x_a - x_b)`. A draw is half
//! a win and half a loss, so a result is just `score` points out of `games`.

use crate::statistics::linalg::{Matrix, inverse_spd, solve_spd};

/// Games between two players, aggregated: `score_a` points for `a` out of `games`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pairing {
    pub a: usize,
    pub b: usize,
    pub games: f64,
    pub score_a: f64,
}

/// The maximum-likelihood ratings and their covariance (inverse observed information).
pub(crate) struct Fit {
    /// One rating per player; the anchor's is 0.
    pub x: Vec<f64>,
    /// Covariance of the ratings, with the anchor's row and column 0.
    pub cov: Matrix,
}

/// Newton steps before giving up; convergence takes about ten.
const MAX_ITERATIONS: usize = 200;
/// Largest step (natural units, ~4e-8 Elo) that counts as converged.
const STEP_TOLERANCE: f64 = 1e-10;

/// The maximum exists and is unique iff, for every split of the players in two groups, each group
/// scored some points against the other: i.e. the "scored against" digraph is strongly connected.
pub(crate) fn mle_exists(players: usize, pairings: &[Pairing]) -> bool {
    let mut edges = Vec::new();
    for p in pairings {
        if p.score_a > 0.0 {
            edges.push((p.a, p.b));
        }
        if p.games - p.score_a > 0.0 {
            edges.push((p.b, p.a));
        }
    }
    let reversed: Vec<_> = edges.iter().map(|&(u, v)| (v, u)).collect();
    reaches_all(players, &edges) && reaches_all(players, &reversed)
}

/// Whether every player can be reached from player 0 along the directed `edges`.
fn reaches_all(players: usize, edges: &[(usize, usize)]) -> bool {
    let mut seen = vec![false; players];
    let mut stack = vec![0];
    seen[0] = true;
    while let Some(node) = stack.pop() {
        for &(from, to) in edges {
            if from == node && !seen[to] {
                seen[to] = true;
                stack.push(to);
            }
        }
    }
    seen.iter().all(|&s| s)
}

/// Maximizes the likelihood with `anchor` fixed at 0. Call only when [`mle_exists`]; returns
/// `None` if Newton's method fails anyway (it should not).
pub(crate) fn maximize(players: usize, anchor: usize, pairings: &[Pairing]) -> Option<Fit> {
    let free: Vec<usize> = (0..players).filter(|&i| i != anchor).collect();
    let mut x = vec![0.0; players];
    for _ in 0..MAX_ITERATIONS {
        let (grad, info) = gradient_and_information(&x, &free, pairings);
        let step = solve_spd(&info, &grad)?;
        let small = step.iter().all(|s| s.abs() < STEP_TOLERANCE);
        let next = line_search(&x, &free, &step, pairings);
        let stalled = next.is_none();
        x = next.unwrap_or(x);
        if small || stalled {
            let (_, info) = gradient_and_information(&x, &free, pairings);
            return Some(Fit {
                cov: expand(&inverse_spd(&info)?, &free, players),
                x,
            });
        }
    }
    None
}

/// The gradient of the log-likelihood and the observed information (minus its Hessian), both
/// restricted to the free (non-anchor) players.
fn gradient_and_information(x: &[f64], free: &[usize], pairings: &[Pairing]) -> (Vec<f64>, Matrix) {
    let mut slot = vec![None; x.len()];
    for (k, &i) in free.iter().enumerate() {
        slot[i] = Some(k);
    }
    let mut grad = vec![0.0; free.len()];
    let mut info = Matrix::zeros(free.len());
    for p in pairings {
        let prob = sigmoid(x[p.a] - x[p.b]);
        let residual = p.score_a - p.games * prob;
        let weight = p.games * prob * (1.0 - prob);
        let (sa, sb) = (slot[p.a], slot[p.b]);
        if let Some(i) = sa {
            grad[i] += residual;
            info.add(i, i, weight);
        }
        if let Some(j) = sb {
            grad[j] -= residual;
            info.add(j, j, weight);
        }
        if let (Some(i), Some(j)) = (sa, sb) {
            info.add(i, j, -weight);
            info.add(j, i, -weight);
        }
    }
    (grad, info)
}

/// Takes the Newton step, halved until the likelihood does not decrease (far from the maximum a
/// full step can overshoot); the slack absorbs rounding once the steps are tiny. `None` if no
/// step length helps: `x` is then the maximum to working precision.
fn line_search(x: &[f64], free: &[usize], step: &[f64], pairings: &[Pairing]) -> Option<Vec<f64>> {
    let base = log_likelihood(x, pairings);
    let floor = base - 1e-12 * (1.0 + base.abs());
    let mut scale = 1.0;
    for _ in 0..60 {
        let mut next = x.to_vec();
        for (&i, s) in free.iter().zip(step) {
            next[i] += scale * s;
        }
        if log_likelihood(&next, pairings) >= floor {
            return Some(next);
        }
        scale *= 0.5;
    }
    None
}

/// `sum score * ln p + (games - score) * ln(1 - p)` over the pairings.
fn log_likelihood(x: &[f64], pairings: &[Pairing]) -> f64 {
    pairings
        .iter()
        .map(|p| {
            let d = x[p.a] - x[p.b];
            -p.score_a * softplus(-d) - (p.games - p.score_a) * softplus(d)
        })
        .sum()
}

/// Puts the free players' covariance back into a full matrix with zeros for the anchor.
fn expand(cov: &Matrix, free: &[usize], players: usize) -> Matrix {
    let mut full = Matrix::zeros(players);
    for (a, &i) in free.iter().enumerate() {
        for (b, &j) in free.iter().enumerate() {
            full.data[i * players + j] = cov.get(a, b);
        }
    }
    full
}

fn sigmoid(d: f64) -> f64 {
    1.0 / (1.0 + (-d).exp())
}

/// `ln(1 + e^y)` without overflow: `-ln sigmoid(d) = softplus(-d)`.
fn softplus(y: f64) -> f64 {
    y.max(0.0) + (-y.abs()).exp().ln_1p()
}
