//! `play` through a pipe: a whole connect-four game against a seeded fast engine, with a bad
//! move, an undo and a hint; the transcript echoes the input; the end of the input ends cleanly.

mod support;

use support::{assert_contains, play, stderr, stdout};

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
    assert!(text.starts_with("moves in the game's notation"), "{text}");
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
