//! Move notation fed arbitrary text, in every game: an error or an action of the board, never a
//! panic. An accepted action's own name parses back to it, `parse_legal` accepts only legal
//! moves, and the move-string readers (`from_moves`) fail or replay a legal game.

use proptest::prelude::*;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::{Game, parse_legal};
use rzero_games::connect4::Connect4;
use rzero_games::go::{Go, GoConfig};
use rzero_games::tictactoe::TicTacToe;

/// Text to parse: arbitrary bytes read lossily, or arbitrary characters, or near misses of
/// real moves (letters, digits, signs and blanks).
fn text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..12)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        any::<String>(),
        "[ a-zA-Z0-9+\\-_.\t\n]{0,8}",
        "(pass|PASS|[a-tA-T])[+\\-]?[0-9]{0,21}",
    ]
}

/// `start` after `plies` random moves (fewer if the game ends), seeded.
fn after<G: Game>(start: &G, plies: usize, seed: u64) -> G {
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut game = start.clone();
    let mut buf = Vec::new();
    for _ in 0..plies {
        if game.status().is_over() {
            break;
        }
        match game.random_action(&mut rng, &mut buf) {
            Some(a) => game.play(a),
            None => break,
        }
    }
    game
}

/// The properties for one game and one text.
fn check<G: Game>(start: &G, text: &str, plies: usize, seed: u64) -> Result<(), TestCaseError> {
    if let Ok(action) = start.parse_action(text) {
        prop_assert!(action < start.num_actions(), "{:?} -> {}", text, action);
        let name = start.action_name(action);
        prop_assert_eq!(start.parse_action(&name), Ok(action), "{:?}", text);
    }
    let game = after(start, plies, seed);
    if let Ok(action) = parse_legal(&game, text) {
        prop_assert!(game.is_legal(action), "{:?} -> {}", text, action);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn tictactoe_notation_never_panics(text in text(), plies in 0usize..9, seed: u64) {
        check(&TicTacToe::default(), &text, plies, seed)?;
        if let Ok(game) = TicTacToe::from_moves(&text) {
            prop_assert!(game.ply() <= 9);
        }
    }

    #[test]
    fn connect4_notation_never_panics(text in text(), plies in 0usize..42, seed: u64) {
        check(&Connect4::default(), &text, plies, seed)?;
        if let Ok(game) = Connect4::from_moves(&text) {
            prop_assert_eq!(game.ply(), text.chars().count());
        }
    }

    #[test]
    fn go_notation_never_panics(text in text(), size in 2usize..=19, plies in 0usize..30, seed: u64) {
        check(&Go::new(GoConfig::with_size(size)), &text, plies, seed)?;
    }
}
