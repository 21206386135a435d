//! Networks trained with Go's extra inputs (`[game.inputs]`: the komi and liberty planes) play
//! where the match's game has none: `arena`, `play` and GTP build the game from `--game`,
//! `--size` and `--komi`, and each network reads positions with its own inputs. A plain network
//! at another komi than its own plays with a warning, as after GTP's `komi`.

use std::path::Path;

use crate::support::{arena, assert_contains, checkpoint, play, stderr, stdout};
use rzero_engine::Game;
use rzero_games::go::{Go, GoConfig, GoInputs};

const LEVERS: GoInputs = GoInputs {
    komi: true,
    liberties: true,
    komi_spread: 2.0,
};

/// An untrained 7x7 checkpoint at `dir`, trained (as its metadata says) at `komi` with `inputs`.
fn go7(dir: &Path, komi: f32, inputs: GoInputs) -> String {
    let game = Go::new(GoConfig {
        size: 7,
        komi,
        inputs,
        ..GoConfig::default()
    });
    checkpoint(&game, dir, 3, 1);
    dir.display().to_string()
}

#[test]
fn a_network_with_inputs_plays_a_match_against_a_plain_one() {
    let tmp = tempfile::tempdir().unwrap();
    let levers = go7(&tmp.path().join("levers"), 9.0, LEVERS);
    let plain = go7(&tmp.path().join("plain"), 9.0, GoInputs::default());
    let out = tmp.path().join("m.jsonl");
    let result = arena(&[
        "--game",
        "go",
        "--size",
        "7",
        "--komi",
        "9",
        "--players",
        &format!("az:{levers}:sims=4"),
        &format!("az:{plain}:sims=4"),
        "--games",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let games = std::fs::read_to_string(&out).unwrap();
    assert_eq!(games.lines().count(), 2, "{games}");
    assert!(!stderr(&result).contains("warning"), "{}", stderr(&result));
}

#[test]
fn a_komi_aware_network_plays_any_komi_and_a_plain_one_warns() {
    let tmp = tempfile::tempdir().unwrap();
    let levers = go7(&tmp.path().join("levers"), 9.0, LEVERS);
    let plain = go7(&tmp.path().join("plain"), 7.5, GoInputs::default());
    let args = |player: &str, komi: &'static str| {
        let spec = format!("az:{player}:sims=4");
        play(
            &[
                "--game", "go", "--size", "7", "--komi", komi, "--player", &spec,
            ],
            "d4\nquit\n",
        )
    };

    let aware = args(&levers, "6.5");
    assert!(aware.status.success(), "{}", stderr(&aware));
    assert!(
        stdout(&aware).contains("rzero (O) plays "),
        "{}",
        stdout(&aware)
    );
    assert!(!stderr(&aware).contains("warning"), "{}", stderr(&aware));

    let warned = args(&plain, "9");
    assert!(warned.status.success(), "{}", stderr(&warned));
    assert!(
        stdout(&warned).contains("rzero (O) plays "),
        "{}",
        stdout(&warned)
    );
    assert_contains(
        &stderr(&warned),
        &["warning: ", "trained at komi 7.5 without a komi input"],
    );
}

#[test]
fn another_board_size_is_still_refused_in_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let levers = go7(&tmp.path().join("levers"), 9.0, LEVERS);
    let result = play(
        &[
            "--game",
            "go",
            "--size",
            "9",
            "--player",
            &format!("az:{levers}:sims=4"),
        ],
        "quit\n",
    );
    assert!(!result.status.success());
    let err = stderr(&result);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert_contains(&err, &["\"size\":7", "\"size\":9"]);
}

#[test]
fn gtp_plays_a_network_with_inputs_at_the_komi_it_is_given() {
    let tmp = tempfile::tempdir().unwrap();
    let levers = go7(&tmp.path().join("levers"), 9.0, LEVERS);
    let input = "boardsize 7\nclear_board\nkomi 5.5\nplay b d4\ngenmove w\nquit\n";
    let result = play(
        &[
            "--game",
            "go",
            "--size",
            "7",
            "--gtp",
            "--player",
            &format!("az:{levers}:sims=4"),
        ],
        input,
    );
    assert!(result.status.success(), "{}", stderr(&result));
    let text = stdout(&result);
    let replies: Vec<&str> = text
        .split("\n\n")
        .map(str::trim)
        .filter(|r| !r.is_empty())
        .collect();
    assert_eq!(replies.len(), 6, "{replies:?}");
    assert!(replies.iter().all(|r| r.starts_with('=')), "{replies:?}");
    let vertex = replies[4].trim_start_matches('=').trim();
    let game = Go::new(GoConfig {
        size: 7,
        ..GoConfig::default()
    });
    assert!(game.parse_action(vertex).is_ok(), "{vertex}");
}
