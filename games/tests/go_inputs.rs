//! Go's extra network inputs (KataGo's komi and liberty planes) and what they change around the
//! network: which checkpoints a configuration accepts and how self-play varies komi. The liberty
//! planes themselves are checked against GNU Go in `go_gnugo.rs`.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::Game;
use rzero_engine::network::checkpoint::check_meta;
use rzero_engine::network::{CheckpointMeta, NetConfig, NetSize};
use rzero_games::go::{Go, GoConfig, GoInputs};

fn go(size: usize, komi: f32, inputs: GoInputs) -> Go {
    Go::new(GoConfig {
        size,
        komi,
        inputs,
        ..GoConfig::default()
    })
}

const KOMI: GoInputs = GoInputs {
    komi: true,
    liberties: false,
    komi_spread: 0.0,
};

#[test]
fn each_input_adds_its_planes() {
    let planes = |inputs| go(9, 7.0, inputs).shape().planes;
    assert_eq!(planes(GoInputs::default()), 17);
    assert_eq!(planes(KOMI), 18);
    let all = GoInputs {
        liberties: true,
        ..KOMI
    };
    assert_eq!(planes(all), 24);
}

#[test]
fn the_komi_plane_is_the_movers_komi_over_the_side() {
    let mut game = go(7, 9.0, KOMI);
    let last_plane = |game: &Go| {
        let mut out = vec![0.0; game.shape().len()];
        game.encode(&mut out);
        out[17 * 49..].to_vec()
    };
    assert_eq!(last_plane(&game), vec![-9.0 / 7.0; 49], "Black gives komi");
    game.play(24);
    assert_eq!(last_plane(&game), vec![9.0 / 7.0; 49], "White receives it");
}

#[test]
fn a_komi_aware_checkpoint_serves_every_komi_and_a_plain_one_only_its_own() {
    for (inputs, other_komi_ok) in [(KOMI, true), (GoInputs::default(), false)] {
        let trained = go(7, 9.0, inputs);
        let net = NetConfig::for_game(&trained, NetSize::new(1, 8));
        let meta = CheckpointMeta::new(&trained, net, 0, 0, String::new());
        assert!(check_meta(&meta, &trained, &net).is_ok());
        let other = check_meta(&meta, &go(7, 7.5, inputs), &net);
        assert_eq!(other.is_ok(), other_komi_ok, "{inputs:?}: {other:?}");
        let resized = check_meta(&meta, &go(9, 9.0, inputs), &net);
        assert!(resized.is_err(), "another size is refused");
    }
}

#[test]
fn self_play_draws_komi_on_the_half_point_grid_around_the_configured_one() {
    let spread = GoInputs {
        komi_spread: 1.0,
        ..KOMI
    };
    let start = go(7, 9.0, spread);
    let mut rng = SmallRng::seed_from_u64(5);
    let mut counts = [0u32; 5];
    for _ in 0..5000 {
        let komi = start.selfplay_start(&mut rng).config().komi;
        let step = (komi - 8.0) * 2.0;
        assert!(
            step.fract() == 0.0 && (0.0..=4.0).contains(&step),
            "komi {komi}"
        );
        counts[step as usize] += 1;
    }
    // 1000 expected each, standard deviation 28.
    assert!(
        counts.iter().all(|&c| (880..=1120).contains(&c)),
        "{counts:?}"
    );
}

#[test]
fn without_a_spread_self_play_keeps_komi_and_the_random_stream() {
    let start = go(7, 9.0, KOMI);
    let mut rng = SmallRng::seed_from_u64(5);
    let mut untouched = rng.clone();
    assert_eq!(start.selfplay_start(&mut rng).config().komi, 9.0);
    assert_eq!(rng.random::<u64>(), untouched.random::<u64>());
}

#[test]
fn a_spread_without_the_komi_plane_is_refused() {
    let config = GoConfig {
        inputs: GoInputs {
            komi_spread: 2.0,
            ..GoInputs::default()
        },
        ..GoConfig::default()
    };
    let err = Go::try_new(config).expect_err("refused");
    assert!(err.to_string().contains("needs inputs.komi"), "{err}");
}

#[test]
fn a_position_read_with_a_networks_inputs_keeps_its_rules_and_encodes_as_if_played_so() {
    let levers = GoInputs {
        liberties: true,
        komi_spread: 2.0,
        ..KOMI
    };
    let (mut plain, mut native) = (go(7, 5.5, GoInputs::default()), go(7, 5.5, levers));
    for action in [24, 25, 17, 18, 31, 49, 23] {
        plain.play(action);
        native.play(action);
    }
    let trained = *go(7, 9.0, levers).config();
    let seen = plain.for_network(&trained);
    assert_eq!(seen.config().komi, 5.5, "the match's komi");
    assert_eq!(
        seen.config().inputs,
        GoInputs {
            komi_spread: 0.0,
            ..levers
        }
    );
    let encoded = |game: &Go| {
        let mut out = vec![0.0; game.shape().len()];
        game.encode(&mut out);
        out
    };
    assert_eq!(encoded(&seen), encoded(&native));
    assert_eq!(seen.status(), plain.status());

    let other_history = GoConfig {
        history: 4,
        ..trained
    };
    assert_eq!(plain.for_network(&other_history).config(), plain.config());
}
