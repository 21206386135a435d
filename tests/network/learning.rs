//! Learning works: a small net fits tic-tac-toe positions labelled by an exact solver.
//!
//! The labeller is a small memoized negamax written for this test (checked against the counts in
//! data/counts/tictactoe.txt); the engine's own solver can replace it.

use std::collections::HashMap;
use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rzero_engine::network::{
    Batch, EvalOptions, NetConfig, NetEvaluator, NetSize, SymmetryUse, TrainConfig, Trainer,
};
use rzero_engine::{Evaluator, Game};
use rzero_games::tictactoe::TicTacToe;

use super::common::{batch_of, random_positions};

/// Game-theoretic values (mover's view) of every reachable position, by hash.
struct Solver {
    values: HashMap<u64, f32>,
    positions: Vec<TicTacToe>,
}

impl Solver {
    fn solve() -> Solver {
        let mut solver = Solver {
            values: HashMap::new(),
            positions: Vec::new(),
        };
        solver.value(&TicTacToe::default());
        solver
    }

    fn value(&mut self, game: &TicTacToe) -> f32 {
        if let Some(&v) = self.values.get(&game.hash()) {
            return v;
        }
        let v = match game.status().value_for(game.to_move()) {
            Some(v) => v,
            None => {
                self.positions.push(*game);
                let mut moves = Vec::new();
                game.legal_actions(&mut moves);
                moves
                    .iter()
                    .map(|&a| -self.value(&after(game, a)))
                    .fold(f32::NEG_INFINITY, f32::max)
            }
        };
        self.values.insert(game.hash(), v);
        v
    }

    /// The moves that keep the game-theoretic value.
    fn optimal_moves(&self, game: &TicTacToe) -> Vec<usize> {
        let best = self.values[&game.hash()];
        (0..9)
            .filter(|&a| game.is_legal(a) && -self.values[&after(game, a).hash()] == best)
            .collect()
    }
}

fn after(game: &TicTacToe, action: usize) -> TicTacToe {
    let mut next = *game;
    next.play(action);
    next
}

/// Reads `key value` from the tic-tac-toe counts in `data/`.
fn count(key: &str) -> usize {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/counts/tictactoe.txt");
    let text = std::fs::read_to_string(path).expect("ground-truth counts");
    let line = text.lines().find(|l| l.starts_with(key)).expect(key);
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// The labelled data set: inputs, policy targets (uniform over optimal moves), values, masks.
fn labelled(solver: &Solver) -> Batch {
    let mut batch = Batch::default();
    let mut encoded = [0.0; 18];
    for pos in &solver.positions {
        pos.encode(&mut encoded);
        batch.inputs.extend_from_slice(&encoded);
        let best = solver.optimal_moves(pos);
        batch.policy.extend((0..9).map(|a| {
            if best.contains(&a) {
                1.0 / best.len() as f32
            } else {
                0.0
            }
        }));
        batch.value.push(solver.values[&pos.hash()]);
        batch.mask.extend((0..9).map(|a| pos.is_legal(a)));
    }
    batch
}

/// Samples `rows` of `data` into a batch.
fn gather(data: &Batch, rows: &[usize]) -> Batch {
    let mut b = Batch::default();
    for &i in rows {
        b.inputs
            .extend_from_slice(&data.inputs[i * 18..(i + 1) * 18]);
        b.policy.extend_from_slice(&data.policy[i * 9..(i + 1) * 9]);
        b.mask.extend_from_slice(&data.mask[i * 9..(i + 1) * 9]);
        b.value.push(data.value[i]);
    }
    b
}

/// Fraction of positions whose highest prior is an optimal move.
fn accuracy(solver: &Solver, options: EvalOptions, trainer: &Trainer) -> f64 {
    let game = TicTacToe::default();
    let mut eval = NetEvaluator::new(trainer.network(), &game, options).unwrap();
    let n = solver.positions.len();
    let (mut priors, mut values) = (vec![0.0; n * 9], vec![0.0; n]);
    eval.evaluate(&solver.positions, &mut priors, &mut values);
    let good = solver
        .positions
        .iter()
        .enumerate()
        .filter(|(i, pos)| {
            let row = &priors[i * 9..(i + 1) * 9];
            let argmax = (0..9).max_by(|&a, &b| row[a].total_cmp(&row[b])).unwrap();
            solver.optimal_moves(pos).contains(&argmax)
        })
        .count();
    good as f64 / n as f64
}

#[test]
fn learns_exact_tictactoe_labels() {
    let solver = Solver::solve();
    let reachable = count("reachable_positions_incl_empty");
    assert_eq!(
        solver.values.len(),
        reachable,
        "the labeller reaches every position"
    );
    assert_eq!(
        solver.positions.len(),
        reachable - count("terminal_positions")
    );
    assert_eq!(
        solver.values[&TicTacToe::default().hash()],
        0.0,
        "perfect play draws"
    );

    let data = labelled(&solver);
    let game = TicTacToe::default();
    let mut trainer =
        Trainer::new(NetConfig::default_for(&game), TrainConfig::default(), 42).unwrap();
    let mut rng = SmallRng::seed_from_u64(7);
    let mut order: Vec<usize> = (0..data.len()).collect();
    let started = Instant::now();
    let (mut first, mut last) = (Vec::new(), Vec::new());
    let (steps, batch) = (1200, 128);
    for step in 0..steps {
        if step % (data.len() / batch) == 0 {
            order.shuffle(&mut rng);
        }
        let at = (step % (data.len() / batch)) * batch;
        let losses = trainer
            .step(&gather(&data, &order[at..at + batch]))
            .unwrap();
        if step < 20 {
            first.push(losses.total);
        } else if step >= steps - 20 {
            last.push(losses.total);
        }
    }
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let (start, end) = (mean(&first), mean(&last));
    let plain = accuracy(&solver, EvalOptions::default(), &trainer);
    let symmetric = EvalOptions {
        symmetry: SymmetryUse::Random,
        ..EvalOptions::default()
    };
    let with_symmetry = accuracy(&solver, symmetric, &trainer);
    eprintln!(
        "loss {start:.3} -> {end:.3}; optimal argmax {:.1}% (random symmetry {:.1}%); {:.1}s",
        100.0 * plain,
        100.0 * with_symmetry,
        started.elapsed().as_secs_f64()
    );
    assert!(end < 0.5 * start, "loss fell from {start} to {end} only");
    assert!(plain >= 0.95, "argmax optimal in {plain}");
    assert!(
        with_symmetry >= 0.95,
        "argmax optimal under symmetries in {with_symmetry}"
    );
}

#[test]
fn training_is_deterministic_for_a_seed() {
    let game = TicTacToe::default();
    let config = NetConfig::for_game(&game, NetSize::new(1, 8));
    let positions = random_positions(&game, 32, 3);
    let batch = batch_of(&positions, &[0.5; 32], &config);
    let run = |seed| {
        let mut t = Trainer::new(config, TrainConfig::default(), seed).unwrap();
        (0..3).map(|_| t.step(&batch).unwrap()).collect::<Vec<_>>()
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn malformed_batches_fail_with_one_clear_line() {
    let game = TicTacToe::default();
    let config = NetConfig::for_game(&game, NetSize::new(1, 8));
    let mut trainer = Trainer::new(config, TrainConfig::default(), 1).unwrap();
    let positions = random_positions(&game, 4, 3);
    let good = batch_of(&positions, &[0.0; 4], &config);
    let error = |b: &Batch, trainer: &mut Trainer| trainer.step(b).unwrap_err().to_string();

    let mut short = good.clone();
    short.inputs.pop();
    assert_eq!(
        error(&short, &mut trainer),
        "batch of 4 has 71 inputs values, expected 72"
    );
    let mut illegal = good.clone();
    let occupied = (0..9).find(|&a| !good.mask[a]).unwrap_or(0);
    illegal.mask[..9].fill(true);
    illegal.mask[occupied] = false;
    illegal.policy[occupied] = 0.5;
    assert!(
        error(&illegal, &mut trainer).starts_with("sample 0 of the batch has policy target 0.5")
    );
    let mut stuck = good.clone();
    stuck.mask[9..18].fill(false);
    assert_eq!(
        error(&stuck, &mut trainer),
        "sample 1 of the batch has no legal move"
    );
    assert_eq!(
        error(&Batch::default(), &mut trainer),
        "empty training batch"
    );
    assert_eq!(trainer.steps(), 0, "no step was taken");
}

#[test]
fn the_learning_rate_can_change_between_steps() {
    let game = TicTacToe::default();
    let config = NetConfig::for_game(&game, NetSize::new(1, 8));
    let positions = random_positions(&game, 32, 4);
    let batch = batch_of(&positions, &[0.5; 32], &config);
    let with_lr = |learning_rate| TrainConfig {
        learning_rate,
        ..TrainConfig::default()
    };
    let mut direct = Trainer::new(config, with_lr(0.01), 7).unwrap();
    let mut changed = Trainer::new(config, with_lr(0.1), 7).unwrap();
    changed.set_learning_rate(0.01).unwrap();
    assert_eq!(changed.learning_rate(), direct.learning_rate());
    for _ in 0..3 {
        assert_eq!(changed.step(&batch).unwrap(), direct.step(&batch).unwrap());
    }
    assert!(changed.set_learning_rate(0.0).is_err());
    assert!(changed.set_learning_rate(f64::NAN).is_err());
}
