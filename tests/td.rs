//! The TD(0) baseline (Sutton & Barto, chapter 1) against the exact solver: self-play alone
//! teaches the greedy player never to lose at tic-tac-toe; tables survive a round trip and bad
//! files are refused with one line.

use rzero_engine::bot::{Bot, MinimaxBot};
use rzero_engine::td::{TdBot, TdConfig, TdLearner, ValueTable};
use rzero_engine::{Game, Player, Status};
use rzero_games::tictactoe::TicTacToe;

/// Plays `td` against the seeded perfect player; returns the outcome for `td`.
fn outcome(td: &mut TdBot, perfect: &mut MinimaxBot<TicTacToe>, td_first: bool) -> f32 {
    let mut game = TicTacToe::default();
    let td_side = if td_first {
        Player::First
    } else {
        Player::Second
    };
    while game.status() == Status::Ongoing {
        let decision = if game.to_move() == td_side {
            Bot::<TicTacToe>::choose(td, &game)
        } else {
            perfect.choose(&game)
        };
        game.play(decision.unwrap().action);
    }
    game.status().value_for(td_side).unwrap()
}

fn trained(games: usize, seed: u64) -> ValueTable {
    let mut learner = TdLearner::new(ValueTable::new(), TdConfig::default(), seed);
    for _ in 0..games {
        learner.self_play(&TicTacToe::default());
    }
    learner.table
}

#[test]
fn self_play_learns_never_to_lose_to_perfect_play() {
    let mut perfect = MinimaxBot::new(Some(4));
    let untrained: f32 = (0..100)
        .map(|g| {
            outcome(
                &mut TdBot::new(ValueTable::new(), g),
                &mut perfect,
                g % 2 == 0,
            )
        })
        .sum();
    assert!(
        untrained < -50.0,
        "an empty table plays at random: {untrained}"
    );
    let table = trained(600_000, 1);
    // About 4,200 of the 5,477 afterstates are ever reached by the learner.
    assert!(table.len() > 4_000, "{} states", table.len());
    for g in 0..100 {
        let mut td = TdBot::new(table.clone(), g);
        assert!(
            outcome(&mut td, &mut perfect, g % 2 == 0) >= 0.0,
            "game {g} lost"
        );
    }
}

#[test]
fn tables_round_trip_and_bad_files_fail_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.json");
    let table = trained(2_000, 2);
    table.save(&path, "tictactoe", 2_000).unwrap();
    assert_eq!(
        ValueTable::load(&path, "tictactoe").unwrap(),
        (table, 2_000)
    );

    let error = |text: &str, game: &str| {
        std::fs::write(&path, text).unwrap();
        let e = ValueTable::load(&path, game).unwrap_err().to_string();
        assert!(!e.contains('\n'), "{e}");
        e
    };
    let good = std::fs::read_to_string(&path).unwrap();
    assert!(error(&good, "connect4").contains("a table for tictactoe, not connect4"));
    assert!(error("{\"format\":\"x\"", "tictactoe").contains("is not a TD(0) table"));
    let other = r#"{"format":"other","game":"tictactoe","games":0,"values":[]}"#;
    assert!(error(other, "tictactoe").contains("format \"other\""));
    let wild = r#"{"format":"rzero-td0-table","game":"tictactoe","games":1,"values":[[7,1.5]]}"#;
    assert!(error(wild, "tictactoe").contains("outside [0, 1]"));
    let missing = ValueTable::load(&dir.path().join("none.json"), "tictactoe")
        .unwrap_err()
        .to_string();
    assert!(missing.starts_with("cannot read"), "{missing}");
}
