//! `play` through a pipe: a whole connect-four game against a seeded fast engine, with a bad
//! move, an undo and a hint; the transcript echoes the input; the end of the input ends cleanly.
//! The first line names the opponent: every shipped model with its iteration, the fallback,
//! checkpoints and other specs. The shipped Go models play at their own komi.

use crate::support::{assert_contains, checkpoint, play, stderr, stdout};
use rzero_arena::models::MODELS;
use rzero_games::tictactoe::TicTacToe;

/// The person's lines: a bad move, a hint, an undo, then every column in turn until the game
/// ends (full columns are refused and the next line tried), then `quit`.
fn script() -> String {
    let mut lines = vec!["4", "9", "hint", "4", "undo"];
    for _ in 0..30 {
        lines.extend(["1", "2", "3", "4", "5", "6", "7"]);
    }
    lines.push("quit");
    lines.join("\n") + "\n"
}

#[test]
fn a_whole_connect4_game_through_a_pipe() {
    let args = ["--game", "connect4", "--player", "mcts:sims=300,seed=7"];
    let result = play(&args, &script());
    let text = stdout(&result);
    assert!(result.status.success(), "{}", stderr(&result));
    assert_contains(
        &text,
        &[
            "your move> 9\ncolumn 9 is out of range 1-7",
            "your move> hint\nhint: ",
            "took back 2 moves",
            "rzero (O) plays ",
            "rzero to win: ",
            "top moves: ",
            "game over: you ",
            "the game is over: type new, undo or quit",
        ],
    );
    assert!(text.trim_end().ends_with("quit"), "{text}");
    // Seeded: the same input gives the same transcript.
    assert_eq!(stdout(&play(&args, &script())), text);
}

#[test]
fn new_swap_and_end_of_input() {
    let input = "b2\nswap\nnew\nswap\nhelp\n";
    let args = [
        "--game",
        "tictactoe",
        "--player",
        "solver",
        "--color",
        "second",
    ];
    let result = play(&args, input);
    let text = stdout(&result);
    assert!(result.status.success(), "{}", stderr(&result));
    // Playing second: the engine opens, then after swap it answers as O.
    assert!(
        text.starts_with("Playing against the perfect solver\nmoves in the game's notation"),
        "{text}"
    );
    assert_contains(
        &text,
        &[
            "new game: you play second (O)\n",
            "rzero (X) plays ",
            "you now play first (X)",
            "rzero (O) plays ",
            "your move> help\nmoves in the game's notation",
        ],
    );
    assert!(
        text.ends_with("your move> \n"),
        "EOF ends the session: {text}"
    );
}

/// The first line of stdout (the terminal game) or stderr (`--gtp`) for `args` and a `quit`.
fn first_line(args: &[&str]) -> String {
    let result = play(args, "quit\n");
    assert!(result.status.success(), "{}", stderr(&result));
    let gtp = args.contains(&"--gtp");
    let text = if gtp {
        stderr(&result)
    } else {
        stdout(&result)
    };
    text.lines().next().unwrap_or_default().to_string()
}

#[test]
fn the_first_line_names_each_shipped_model_with_its_iteration_and_simulations() {
    for model in MODELS {
        let meta: serde_json::Value = serde_json::from_slice(model.meta).unwrap();
        let sims = model
            .options
            .split(',')
            .find_map(|o| o.strip_prefix("sims="));
        let want = format!(
            "Playing against az:{} (iteration {}, {} simulations a move)",
            model.name,
            meta["iteration"],
            sims.unwrap()
        );
        let size = model.size.to_string();
        let mut args = vec!["--gtp", "--game", model.game];
        if model.game == "go" {
            args.extend(["--size", &size]);
        }
        assert_eq!(first_line(&args), want);
        args.remove(0);
        assert_eq!(first_line(&args), want, "the terminal game says it too");
    }
}

#[test]
fn the_first_line_names_the_fallback_checkpoints_and_other_players() {
    // No model ships for 8x8 Go: rollout UCT.
    let line = first_line(&["--gtp", "--game", "go", "--size", "8"]);
    let sims = line
        .strip_prefix("Playing against rollout UCT (")
        .and_then(|rest| rest.strip_suffix(" simulations a move; no model ships for go 8x8)"));
    assert!(sims.is_some_and(|s| s.parse::<u32>().is_ok()), "{line}");

    let dir = tempfile::tempdir().unwrap();
    checkpoint(&TicTacToe::default(), dir.path(), 1, 17);
    let spec = format!("az:{}:sims=8", dir.path().display());
    let want = format!(
        "Playing against az:{} (iteration 17, 8 simulations a move)",
        dir.path().display()
    );
    assert_eq!(
        first_line(&["--game", "tictactoe", "--player", &spec]),
        want
    );
    let cases = [
        ("mcts:sims=300", "rollout UCT (300 simulations a move)"),
        ("mcts:time=0.5", "rollout UCT (0.5 s a move)"),
        (
            "mcts:time=2,sims=50",
            "rollout UCT (2.0 s or 50 simulations a move)",
        ),
        ("random", "random"),
    ];
    for (spec, want) in cases {
        let line = first_line(&["--game", "tictactoe", "--player", spec]);
        assert_eq!(line, format!("Playing against {want}"));
    }
}

/// The shipped Go models play at the komi they were trained and measured at, the board's fair
/// komi (7x7: 9, 9x9: 7), unless told otherwise; other players keep the rules' default. An empty
/// board's count is the komi alone.
#[test]
fn the_shipped_go_models_play_at_their_own_komi() {
    let score = |size: &str, extra: &[&str]| {
        let mut args = vec!["--gtp", "--game", "go", "--size", size];
        args.extend(extra);
        let out = play(&args, "final_score\nquit\n");
        assert!(out.status.success(), "{}", stderr(&out));
        stdout(&out).lines().next().unwrap_or_default().to_string()
    };
    assert_eq!(score("7", &[]), "= W+9");
    assert_eq!(score("9", &[]), "= W+7");
    assert_eq!(score("7", &["--komi", "6.5"]), "= W+6.5");
    assert_eq!(score("9", &["--player", "random"]), "= W+7.5");
}
