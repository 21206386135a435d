//! Random opening lines (`rzero_engine::opening`): legal, never game-ending, filtered, seeded.
//!
//! `cargo test --release -p rzero --test integration opening::`

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::Action;
use rzero_engine::Game;
use rzero_engine::opening::{random_line, random_opening};
use rzero_games::tictactoe::TicTacToe;

/// A seeded line of up to `plies` from the empty board, skipping `banned`.
fn line(seed: u64, plies: usize, banned: Option<Action>) -> Vec<Action> {
    let mut rng = SmallRng::seed_from_u64(seed);
    random_line(&TicTacToe::default(), plies, &mut rng, |_, a| {
        Some(a) != banned
    })
}

/// Lines asked for 9 plies: tic-tac-toe's 9th ply fills the board and ends the game, so no line
/// is longer than 8, each is legal, leaves the game running and, with a seed, repeats.
#[test]
fn lines_are_legal_and_stop_before_the_game_ends() {
    let mut longest = 0;
    for seed in 0..200 {
        let moves = line(seed, 9, None);
        assert_eq!(moves, line(seed, 9, None), "seed {seed}");
        let mut game = TicTacToe::default();
        for &a in &moves {
            assert!(game.is_legal(a), "seed {seed}: {a} is illegal");
            game.play(a);
            assert!(
                !game.status().is_over(),
                "seed {seed}: the line ended the game"
            );
        }
        assert!(moves.len() <= 8);
        longest = longest.max(moves.len());
    }
    assert_eq!(longest, 8, "some line should run to the last non-final ply");
}

/// The filter rules actions out (here the centre), and an opening is its line played out.
#[test]
fn the_filter_is_respected_and_openings_play_the_line() {
    for seed in 0..100 {
        let moves = line(seed, 4, Some(4));
        assert_eq!(moves.len(), 4, "four plies cannot end tic-tac-toe");
        assert!(
            !moves.contains(&4),
            "seed {seed}: {moves:?} plays the centre"
        );
        let mut rng = SmallRng::seed_from_u64(seed);
        let opening = random_opening(&TicTacToe::default(), 4, &mut rng);
        let mut game = TicTacToe::default();
        line(seed, 4, None).iter().for_each(|&a| game.play(a));
        assert_eq!(opening, game);
    }
}
