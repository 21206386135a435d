//! Strength measures of a network: short matches (against the previous checkpoint, against
//! rollout UCT) and the share of optimal moves on solved positions.

use rand::Rng;
use rand::rngs::SmallRng;
use rand::seq::index;
use rzero_engine::bot::{Bot, MctsBot};
use rzero_engine::contest::{BotSeat, Contestant, Ending, mean_score, play_pairs};
use rzero_engine::network::{EvalOptions, InferenceNet, NetEvaluator};
use rzero_engine::oracle::{self, Oracle, Problem};
use rzero_engine::search::{Budget, SearchConfig};
use rzero_engine::{Evaluator, Game};

/// Random plies that open each pair of match games (the pair swaps colours), so deterministic
/// players do not replay one game.
const OPENING_PLIES: usize = 2;
/// Positions per network call when scoring solved positions.
const CHUNK: usize = 256;

/// A searching player of `net` with `search` (noise and temperature off, the MCTS-solver on,
/// as in the rollout reference).
pub fn net_bot<G: Game>(
    net: InferenceNet,
    game: &G,
    search: SearchConfig,
    simulations: usize,
) -> Result<MctsBot<G, NetEvaluator<G>>, String> {
    let evaluator = NetEvaluator::new(net, game, EvalOptions::default()).map_err(|e| e.0)?;
    let config = SearchConfig {
        budget: Budget::simulations(simulations.max(1) as u32),
        root_noise: false,
        temperature: 0.0,
        solver: true,
        ..search
    };
    MctsBot::new("net", config, evaluator).map_err(|e| e.to_string())
}

/// The score of `a` against `b` (wins + draws / 2, per game) over `games` games from `game`
/// in colour-swapped pairs, each pair opening with the same random plies. A bot that fails
/// stops the evaluation with its error rather than losing the game.
pub fn match_score<G: Game>(
    game: &G,
    a: &mut dyn Bot<G>,
    b: &mut dyn Bot<G>,
    games: usize,
    rng: &mut SmallRng,
) -> Result<f64, String> {
    let seats: [&mut dyn Contestant<G>; 2] = [&mut BotSeat(a), &mut BotSeat(b)];
    let played = play_pairs(game, seats, games, OPENING_PLIES, rng);
    for pair in &played {
        if let Ending::Lost { why, .. } = &pair.played.ending {
            return Err(format!("an evaluation game failed: {why}"));
        }
    }
    Ok(mean_score(&played))
}

/// The share of solved positions where the network's top prior is an optimal move, on the
/// game's [`Oracle::EVAL_SAMPLE`] (every reachable tic-tac-toe position; a sample of Pons'
/// Test_L2_R1 connect-four lines). `None` for games without one.
pub fn optimal_share<G: Oracle>(
    game: &G,
    net: &InferenceNet,
    rng: &mut SmallRng,
) -> Result<Option<f64>, String> {
    let Some(sample) = G::EVAL_SAMPLE else {
        return Ok(None);
    };
    let positions = G::set_positions(sample.set).map_err(|e| e.to_string())?;
    let positions = sample_positions(positions, sample.positions, rng);
    let set = oracle::solve(G::set_title(sample.set), positions).map_err(|e| e.to_string())?;
    share(game, net, &set.problems).map(Some)
}

/// `take` of `positions` at random (all, in order, when there are no more).
fn sample_positions<G>(mut positions: Vec<G>, take: usize, rng: &mut SmallRng) -> Vec<G> {
    if take >= positions.len() {
        return positions;
    }
    let seed: u64 = rng.random();
    let mut pick = <SmallRng as rand::SeedableRng>::seed_from_u64(seed);
    let mut chosen = index::sample(&mut pick, positions.len(), take).into_vec();
    chosen.sort_unstable_by(|a, b| b.cmp(a));
    let mut taken: Vec<G> = chosen
        .into_iter()
        .map(|i| positions.swap_remove(i))
        .collect();
    taken.reverse();
    taken
}

/// The share of `problems` where the network's top prior is an optimal move.
fn share<G: Game>(game: &G, net: &InferenceNet, problems: &[Problem<G>]) -> Result<f64, String> {
    let options = EvalOptions {
        cache_size: 0,
        ..EvalOptions::default()
    };
    let mut evaluator = NetEvaluator::new(net.clone(), game, options).map_err(|e| e.0)?;
    let a = game.num_actions();
    let mut hits = 0;
    for chunk in problems.chunks(CHUNK) {
        let positions: Vec<G> = chunk.iter().map(|p| p.position.clone()).collect();
        let mut priors = vec![0.0; chunk.len() * a];
        let mut values = vec![0.0; chunk.len()];
        evaluator.evaluate(&positions, &mut priors, &mut values);
        for (row, problem) in priors.chunks_exact(a).zip(chunk) {
            let top = (0..a).fold(0, |b, i| if row[i] > row[b] { i } else { b });
            hits += usize::from(problem.optimal.contains(&top));
        }
    }
    Ok(hits as f64 / problems.len().max(1) as f64)
}
