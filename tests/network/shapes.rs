//! Encodings and action spaces, masked priors, batching, caching and batch-norm folding.

use rzero_engine::network::{
    EvalOptions, InferenceNet, NetConfig, NetEvaluator, NetSize, SymmetryUse, TrainConfig, Trainer,
};
use rzero_engine::{Evaluator, Game};
use rzero_games::connect4::Connect4;
use rzero_games::go::Go;
use rzero_games::tictactoe::TicTacToe;

use super::common::{batch_of, encode_all, random_positions};

/// Builds the game's default net and checks output shapes and masked priors under every
/// symmetry mode.
fn check_game<G: Game>(start: G) {
    let config = NetConfig::default_for(&start);
    assert_eq!(config.input, start.shape());
    assert_eq!(config.num_actions, start.num_actions());
    let net = Trainer::new(config, TrainConfig::default(), 1)
        .unwrap()
        .network();
    let (n, a) = (16, start.num_actions());
    let positions = random_positions(&start, n, 7);
    let (logits, values) = net.predict(&encode_all(&positions, start.shape().len()), n);
    assert_eq!((logits.len(), values.len()), (n * a, n));

    for symmetry in [
        SymmetryUse::Identity,
        SymmetryUse::Random,
        SymmetryUse::Average,
    ] {
        let options = EvalOptions {
            symmetry,
            ..EvalOptions::default()
        };
        let mut eval = NetEvaluator::new(net.clone(), &start, options).unwrap();
        let (mut priors, mut values) = (vec![f32::NAN; n * a], vec![f32::NAN; n]);
        eval.evaluate(&positions, &mut priors, &mut values);
        for (i, pos) in positions.iter().enumerate() {
            let row = &priors[i * a..(i + 1) * a];
            let legal_sum: f32 = (0..a).filter(|&m| pos.is_legal(m)).map(|m| row[m]).sum();
            assert!((legal_sum - 1.0).abs() < 1e-5, "priors sum to {legal_sum}");
            for (m, &p) in row.iter().enumerate() {
                assert!(p >= 0.0, "negative prior {p}");
                assert!(pos.is_legal(m) || p == 0.0, "prior {p} on illegal move {m}");
            }
            assert!((-1.0..=1.0).contains(&values[i]), "value {}", values[i]);
        }
    }
}

#[test]
fn tictactoe_shapes_and_masked_priors() {
    check_game(TicTacToe::default());
}

#[test]
fn connect4_shapes_and_masked_priors() {
    let game = Connect4::default();
    assert_eq!((game.shape().len(), game.num_actions()), (2 * 6 * 7, 7));
    check_game(game);
}

#[test]
fn go_shapes_and_masked_priors() {
    let game = Go::default();
    assert_eq!((game.shape().len(), game.num_actions()), (17 * 9 * 9, 82));
    check_game(game);
}

#[test]
fn refuses_a_net_of_another_shape() {
    let game = TicTacToe::default();
    let mut config = NetConfig::default_for(&game);
    config.num_actions = 10;
    let net = Trainer::new(config, TrainConfig::default(), 1)
        .unwrap()
        .network();
    let err = NetEvaluator::new(net, &game, EvalOptions::default())
        .err()
        .expect("a 10-action net must not evaluate tic-tac-toe");
    assert_eq!(
        err.to_string(),
        "network takes 2x3x3 inputs and 10 actions, tictactoe has 2x3x3 and 9"
    );
}

fn evaluate_all(
    eval: &mut NetEvaluator<TicTacToe>,
    positions: &[TicTacToe],
) -> (Vec<f32>, Vec<f32>) {
    let (mut priors, mut values) = (vec![0.0; positions.len() * 9], vec![0.0; positions.len()]);
    eval.evaluate(positions, &mut priors, &mut values);
    (priors, values)
}

fn trained_net() -> (Trainer, Vec<TicTacToe>) {
    let game = TicTacToe::default();
    let config = NetConfig::for_game(&game, NetSize::new(2, 16));
    let mut trainer = Trainer::new(config, TrainConfig::default(), 3).unwrap();
    let positions = random_positions(&game, 64, 11);
    let values: Vec<f32> = (0..64).map(|i| (i % 3) as f32 - 1.0).collect();
    let batch = batch_of(&positions, &values, &config);
    for _ in 0..5 {
        trainer.step(&batch).unwrap();
    }
    (trainer, positions)
}

#[test]
fn batched_equals_one_at_a_time_and_cache_hits_are_exact() {
    let (trainer, positions) = trained_net();
    let game = TicTacToe::default();
    let no_cache = EvalOptions {
        cache_size: 0,
        ..EvalOptions::default()
    };
    let mut eval = NetEvaluator::new(trainer.network(), &game, no_cache).unwrap();
    let (batched_p, batched_v) = evaluate_all(&mut eval, &positions);
    for (i, pos) in positions.iter().enumerate() {
        let (p, v) = evaluate_all(&mut eval, std::slice::from_ref(pos));
        assert!((v[0] - batched_v[i]).abs() < 1e-5);
        for (x, y) in p.iter().zip(&batched_p[i * 9..(i + 1) * 9]) {
            assert!((x - y).abs() < 1e-5, "batched {y} vs single {x}");
        }
    }

    let mut cached = NetEvaluator::new(trainer.network(), &game, EvalOptions::default()).unwrap();
    let first = evaluate_all(&mut cached, &positions);
    let (hits_before, _) = cached.cache_stats();
    let second = evaluate_all(&mut cached, &positions);
    let (hits, lookups) = cached.cache_stats();
    assert_eq!(first, second, "cache returns what the network said");
    // Random play repeats some positions inside one batch too, so count only the second pass.
    assert_eq!(hits - hits_before, positions.len() as u64);
    assert_eq!(lookups, 2 * positions.len() as u64);
}

#[test]
fn folded_batch_norm_matches_the_eval_mode_net() {
    let (trainer, positions) = trained_net();
    let inputs = encode_all(&positions, 18);
    let (want_p, want_v) = trainer.net().predict(&inputs, 64);
    let fused: InferenceNet = trainer.network();
    let (got_p, got_v) = fused.predict(&inputs, 64);
    let close = |a: &[f32], b: &[f32]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-4);
    assert!(close(&want_p, &got_p) && close(&want_v, &got_v));
    // Five steps moved the running statistics away from (0, 1), so the fold is exercised.
    assert!(want_v.iter().any(|v| v.abs() > 1e-3));
}

#[test]
fn chunked_batches_match_smaller_batches() {
    // 500 tic-tac-toe positions span three chunks of the row gather (the last one partial).
    let (trainer, _) = trained_net();
    let game = TicTacToe::default();
    let positions = random_positions(&game, 500, 13);
    let inputs = encode_all(&positions, 18);
    let fused = trainer.network();
    let (all_p, all_v) = fused.predict(&inputs, 500);
    let (ref_p, ref_v) = trainer.net().predict(&inputs, 500);
    let (two_p, two_v) = fused.predict_threads(&inputs, 500, 2);
    for k in (0..500).step_by(7) {
        let (p, v) = fused.predict(&inputs[k * 18..(k + 1) * 18], 1);
        assert!((v[0] - all_v[k]).abs() < 1e-5 && (v[0] - ref_v[k]).abs() < 1e-4);
        assert!((two_v[k] - all_v[k]).abs() < 1e-5);
        for a in 0..9 {
            assert!((p[a] - all_p[k * 9 + a]).abs() < 1e-5);
            assert!((two_p[k * 9 + a] - all_p[k * 9 + a]).abs() < 1e-5);
            assert!((p[a] - ref_p[k * 9 + a]).abs() < 1e-4);
        }
    }
}

/// One position's priors and value.
fn evaluate_one(eval: &mut NetEvaluator<Connect4>, pos: &Connect4) -> (Vec<f32>, f32) {
    let (mut priors, mut values) = (vec![0.0; 7], vec![0.0]);
    eval.evaluate(std::slice::from_ref(pos), &mut priors, &mut values);
    (priors, values[0])
}

#[test]
fn averaging_the_mirror_views_gives_mirror_images_the_same_evaluation() {
    let game = Connect4::default();
    let config = NetConfig::for_game(&game, NetSize::new(2, 16));
    let net = Trainer::new(config, TrainConfig::default(), 5)
        .unwrap()
        .network();
    let options = |symmetry| EvalOptions {
        symmetry,
        cache_size: 0,
        ..EvalOptions::default()
    };
    let mut plain = NetEvaluator::new(net.clone(), &game, options(SymmetryUse::Identity)).unwrap();
    let mut mean = NetEvaluator::new(net, &game, options(SymmetryUse::Average)).unwrap();
    let after = |moves: &[usize]| {
        let mut pos = game;
        moves.iter().for_each(|&m| pos.play(m));
        pos
    };
    let (left, right) = (after(&[3, 2, 2, 5, 1]), after(&[3, 4, 4, 1, 5]));

    let (pl, vl) = evaluate_one(&mut plain, &left);
    let (pr, vr) = evaluate_one(&mut plain, &right);
    assert!(
        (vl - vr).abs() > 1e-4,
        "an untrained net sees the mirror images alike"
    );
    let (ml, mvl) = evaluate_one(&mut mean, &left);
    let (mr, mvr) = evaluate_one(&mut mean, &right);
    assert!((mvl - (vl + vr) / 2.0).abs() < 1e-5 && (mvr - mvl).abs() < 1e-5);
    for c in 0..7 {
        assert!(
            (ml[c] - (pl[c] + pr[6 - c]) / 2.0).abs() < 1e-5,
            "column {c}"
        );
        assert!((ml[c] - mr[6 - c]).abs() < 1e-5, "column {c}");
    }
    let (empty, _) = evaluate_one(&mut mean, &game);
    (0..7).for_each(|c| assert!((empty[c] - empty[6 - c]).abs() < 1e-5));
}
