//! KataGo's auxiliary heads: a network with ownership and score heads learns the end of Go
//! games (the targets are `Go::final_ownership` and `Go::final_score`, which `games` checks
//! against GNU Go's counts), reports their losses, saves and loads them, and is refused where a
//! plain architecture is asked for. The search's inference, which skips the heads, is unchanged.

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint;
use rzero_engine::network::{Batch, NetConfig, NetSize, TrainConfig, Trainer};
use rzero_engine::{Game, Player, legal_mask};
use rzero_games::go::{Go, GoConfig};

use super::common::Scratch;

fn go5() -> Go {
    Go::new(GoConfig {
        size: 5,
        komi: 7.5,
        ..GoConfig::default()
    })
}

fn with_heads(game: &Go) -> NetConfig {
    let size = NetSize {
        ownership: true,
        score: true,
        ..NetSize::new(2, 16)
    };
    NetConfig::for_game(game, size)
}

/// The last `tail` positions of each of `games` seeded random games, with the game's final
/// ownership and margin for the side to move as targets, a uniform policy and the outcome.
fn end_positions(games: usize, tail: usize, seed: u64) -> Batch {
    let start = go5();
    let (len, a) = (start.shape().len(), start.num_actions());
    let mut rng = SmallRng::seed_from_u64(seed);
    let (mut buf, mut legal, mut batch) = (Vec::new(), vec![false; a], Batch::default());
    for _ in 0..games {
        let mut game = start.clone();
        let mut line = vec![game.clone()];
        while let Some(action) = game.random_action(&mut rng, &mut buf) {
            game.play(action);
            line.push(game.clone());
        }
        let owners = game.final_ownership().unwrap();
        let score = game.final_score().unwrap();
        let ongoing = line.iter().filter(|p| !p.status().is_over());
        for position in ongoing.rev().take(tail) {
            let sign = if position.to_move() == Player::First {
                1.0
            } else {
                -1.0
            };
            let mut planes = vec![0.0; len];
            position.encode(&mut planes);
            batch.inputs.extend(planes);
            legal_mask(position, &mut legal, &mut buf);
            let k = legal.iter().filter(|&&l| l).count() as f32;
            batch
                .policy
                .extend(legal.iter().map(|&l| if l { 1.0 / k } else { 0.0 }));
            batch.mask.extend_from_slice(&legal);
            batch.value.push(sign * score.signum());
            batch
                .ownership
                .extend(owners.iter().map(|&o| sign * f32::from(o)));
            batch.score.push(sign * score / 25.0);
        }
    }
    batch
}

#[test]
fn the_heads_learn_the_final_owners_and_margin_of_go_games() {
    let game = go5();
    let batch = end_positions(24, 6, 3);
    let config = TrainConfig {
        learning_rate: 3e-3,
        ..TrainConfig::default()
    };
    let mut trainer = Trainer::new(with_heads(&game), config, 1).unwrap();
    let first = trainer.step(&batch).unwrap();
    let mut last = first;
    for _ in 0..120 {
        last = trainer.step(&batch).unwrap();
    }
    let (own0, own1) = (first.ownership.unwrap(), last.ownership.unwrap());
    let (score0, score1) = (first.score.unwrap(), last.score.unwrap());
    // Untrained, the owners are no better than coin flips (ln 2 nats).
    assert!(own0 > 0.6, "{own0}");
    assert!(own1 < 0.5 * own0, "ownership loss {own0} -> {own1}");
    assert!(score1 < 0.5 * score0, "score loss {score0} -> {score1}");
    let c = trainer.config();
    let weighted = last.value * c.value_weight as f32
        + last.policy
        + own1 * c.ownership_weight as f32
        + score1 * c.score_weight as f32;
    assert!((last.total - weighted).abs() < 1e-4 * weighted, "{last:?}");
}

#[test]
fn a_plain_network_reports_no_auxiliary_losses_and_ignores_their_targets() {
    let game = go5();
    let batch = end_positions(4, 3, 5);
    let plain = NetConfig::for_game(&game, NetSize::new(1, 8));
    let mut trainer = Trainer::new(plain, TrainConfig::default(), 1).unwrap();
    let losses = trainer.step(&batch).unwrap();
    assert_eq!((losses.ownership, losses.score), (None, None));

    let mut headed = Trainer::new(with_heads(&game), TrainConfig::default(), 1).unwrap();
    let without = Batch {
        ownership: Vec::new(),
        ..batch
    };
    let err = headed.step(&without).unwrap_err().to_string();
    assert!(err.contains("0 ownership values, expected 300"), "{err}");
}

#[test]
fn checkpoints_keep_the_heads_and_a_plain_architecture_refuses_them() {
    let game = go5();
    let batch = end_positions(4, 3, 7);
    let config = with_heads(&game);
    let mut trainer = Trainer::new(config, TrainConfig::default(), 2).unwrap();
    trainer.step(&batch).unwrap();
    let scratch = Scratch::new("heads");
    let dir = scratch.join("ckpt");
    trainer.save_checkpoint(&dir, &game, 1, "h".into()).unwrap();

    let (net, meta) = checkpoint::load(&dir, &game, &config, &Device::flex()).unwrap();
    assert_eq!(meta.net, config);
    assert!(net.ownership.is_some() && net.score_out.is_some());
    let planes = &batch.inputs[..game.shape().len()];
    assert_eq!(net.predict(planes, 1), trainer.net().predict(planes, 1));

    let plain = NetConfig::for_game(&game, NetSize::new(2, 16));
    let err = match checkpoint::load(&dir, &game, &plain, &Device::flex()) {
        Ok(_) => panic!("a plain architecture loaded a checkpoint with heads"),
        Err(e) => e.to_string(),
    };
    assert_eq!(
        err,
        "checkpoint has ownership and score heads, config asks for no auxiliary heads"
    );
}
