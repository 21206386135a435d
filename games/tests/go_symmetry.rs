//! The rules and the encoding commute with the board's symmetries: replaying a random game
//! through a symmetry gives the mapped legal set and the mapped encoding, and the inverse
//! symmetry maps them back.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::{Action, Game, Symmetry};
use rzero_games::go::{Go, GoConfig, GoInputs};

/// A random game of up to `plies` plies on `size` x `size`; returns its moves.
fn random_moves(size: usize, seed: u64, plies: usize) -> Vec<Action> {
    let mut go = Go::new(GoConfig::with_size(size));
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut buf = Vec::new();
    let mut moves = Vec::new();
    while moves.len() < plies {
        let Some(a) = go.random_action(&mut rng, &mut buf) else {
            break;
        };
        go.play(a);
        moves.push(a);
    }
    moves
}

/// The game after `moves`, encoded with every extra input (they must commute too).
fn replay(size: usize, moves: impl IntoIterator<Item = Action>) -> Go {
    let mut go = Go::new(GoConfig {
        inputs: GoInputs {
            komi: true,
            liberties: true,
            komi_spread: 0.0,
        },
        ..GoConfig::with_size(size)
    });
    for a in moves {
        assert!(go.is_legal(a), "mapped move {a} is illegal in\n{go}");
        go.play(a);
    }
    go
}

fn legal(go: &Go) -> Vec<Action> {
    let mut out = Vec::new();
    go.legal_actions(&mut out);
    out
}

fn encoding(go: &Go) -> Vec<f32> {
    let mut out = vec![f32::NAN; go.shape().len()];
    go.encode(&mut out);
    out
}

/// `actions` mapped through `sym`, sorted.
fn mapped(sym: &Symmetry, actions: &[Action]) -> Vec<Action> {
    let mut out: Vec<Action> = actions.iter().map(|&a| sym.action(a)).collect();
    out.sort_unstable();
    out
}

fn planes(sym: &Symmetry, src: &[f32]) -> Vec<f32> {
    let mut out = vec![0.0; src.len()];
    sym.apply_planes(src, &mut out);
    out
}

proptest! {
    #![proptest_config(Config {
        cases: 40,
        rng_seed: RngSeed::Fixed(0x5EED_0060),
        failure_persistence: None,
        ..Config::default()
    })]

    #[test]
    fn go_play_commutes_with_symmetries(size in 2usize..=7, seed: u64, plies in 0usize..120) {
        let moves = random_moves(size, seed, plies);
        let original = replay(size, moves.iter().copied());
        let (legal0, enc0) = (legal(&original), encoding(&original));
        for sym in original.symmetries() {
            let image = replay(size, moves.iter().map(|&a| sym.action(a)));
            let (legal1, enc1) = (legal(&image), encoding(&image));
            prop_assert_eq!(&legal1, &mapped(&sym, &legal0));
            prop_assert_eq!(&enc1, &planes(&sym, &enc0));
            let inverse = sym.inverse();
            prop_assert_eq!(&mapped(&inverse, &legal1), &legal0);
            prop_assert_eq!(&planes(&inverse, &enc1), &enc0);
            prop_assert_eq!(image.captures(), original.captures());
            prop_assert_eq!(image.status(), original.status());
        }
    }
}

#[test]
fn go_encoding_layout_follows_the_side_to_move() {
    let mut go = Go::new(GoConfig {
        size: 3,
        history: 2,
        ..GoConfig::default()
    });
    go.play(go.parse_action("B1").unwrap());
    go.play(go.parse_action("A3").unwrap());
    // Black to move: plane 0 Black now, 1 White now, 2 Black a ply ago, 3 White a ply ago, 4 ones.
    let enc = encoding(&go);
    assert_eq!(go.shape().planes, 5);
    let plane = |k: usize| &enc[k * 9..(k + 1) * 9];
    assert_eq!(plane(0), [0., 1., 0., 0., 0., 0., 0., 0., 0.]);
    assert_eq!(plane(1), [0., 0., 0., 0., 0., 0., 1., 0., 0.]);
    assert_eq!(plane(2), [0., 1., 0., 0., 0., 0., 0., 0., 0.]);
    assert_eq!(plane(3), [0.; 9]);
    assert_eq!(plane(4), [1.; 9]);
    go.play(go.pass_action());
    // White to move: its own stones come first and the last plane is zero.
    let enc = encoding(&go);
    let plane = |k: usize| &enc[k * 9..(k + 1) * 9];
    assert_eq!(plane(0), [0., 0., 0., 0., 0., 0., 1., 0., 0.]);
    assert_eq!(plane(1), [0., 1., 0., 0., 0., 0., 0., 0., 0.]);
    assert_eq!(plane(2), [0., 0., 0., 0., 0., 0., 1., 0., 0.]);
    assert_eq!(plane(3), [0., 1., 0., 0., 0., 0., 0., 0., 0.]);
    assert_eq!(plane(4), [0.; 9]);
}
