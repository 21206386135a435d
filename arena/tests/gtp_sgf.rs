//! GTP `loadsgf` on game records GNU Go wrote (`data/go/sgf/`): every position loaded from a
//! record matches GNU Go's own board for it (three 7x7 games of `data/go/`, their boards after
//! every move recorded by GNU Go) and the position reached by playing the moves over GTP;
//! `printsgf` after `loadsgf` gives the record's moves back; bad files get one-line errors and
//! leave the game as it was.

use std::io::Read;

use crate::support::session::Session;
use flate2::read::GzDecoder;
use serde_json::Value;

/// A record of `data/go/sgf/`.
fn record(name: &str) -> String {
    format!("{}/../data/go/sgf/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Game `number` of the 7x7 GNU Go games (`data/go/`).
fn gnugo_game(number: u64) -> Value {
    let path = format!(
        "{}/../data/go/go7x7_positional_superko.jsonl.gz",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut text = String::new();
    std::fs::File::open(&path)
        .and_then(|f| GzDecoder::new(f).read_to_string(&mut text))
        .unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    text.lines()
        .map(|line| serde_json::from_str::<Value>(line).unwrap())
        .find(|game| game["game"] == number)
        .unwrap()
}

/// The board `showboard` shows, in action order (bottom row first), as `.`, `X` and `O`; and
/// its captures line.
fn board(session: &mut Session) -> (String, String) {
    let lines = session.ask("showboard");
    let mut rows: Vec<String> = lines[1..]
        .iter()
        .take_while(|line| line.trim_start().starts_with(|c: char| c.is_ascii_digit()))
        .map(|line| line.split_whitespace().skip(1).collect())
        .collect();
    rows.reverse();
    let captures = lines.iter().find(|l| l.starts_with("captures")).unwrap();
    (rows.concat(), captures.clone())
}

/// The moves of an SGF text as `B dd`, `W ` (pass), read by pattern, independently of the
/// reader under test.
fn sgf_moves(sgf: &str) -> Vec<String> {
    let mut moves = Vec::new();
    let mut rest = sgf;
    while let Some(i) = rest.find([';', ']']) {
        rest = &rest[i + 1..];
        let rest_trim = rest.trim_start();
        for colour in ["B[", "W["] {
            if let Some(value) = rest_trim.strip_prefix(colour) {
                let end = value.find(']').unwrap();
                moves.push(format!("{} {}", &colour[..1], &value[..end]));
            }
        }
    }
    moves
}

#[test]
fn loaded_positions_match_gnugos_boards_move_by_move() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    for number in [0, 2, 10] {
        let game = gnugo_game(number);
        let moves = game["moves"].as_array().unwrap();
        let file = record(&format!("gnugo_7x7_game{number}.sgf"));
        let last = moves.len() + 1;
        for move_number in [1, 2, 3, 10, 25, 40, last - 1, last, last + 5] {
            let move_number = move_number.min(last);
            let answer = session.ask(&format!("loadsgf {file} {move_number}"));
            assert_eq!(answer, ["= "], "game {number} move {move_number}");
            let (stones, captures) = board(&mut session);
            let (expected, [black, white]) = match move_number {
                1 => (".".repeat(49), [0, 0]),
                n => {
                    let m = &moves[n - 2];
                    let c = &m["captures_after"];
                    let caps = [c[0].as_u64().unwrap(), c[1].as_u64().unwrap()];
                    (m["board_after"].as_str().unwrap().to_string(), caps)
                }
            };
            assert_eq!(stones, expected, "game {number} before move {move_number}");
            assert_eq!(captures, format!("captures: Black {black}, White {white}"));
        }
        // The whole record: the game is over, scored as GNU Go scored it.
        assert_eq!(session.ask(&format!("loadsgf {file}")), ["= "]);
        assert_eq!(board(&mut session).0, game["final_board"].as_str().unwrap());
        let score = game["gnugo_final_score"].as_str().unwrap();
        assert_eq!(session.ask("final_score"), [format!("= {score}")]);
        assert_eq!(session.ask("genmove b"), ["= pass"]);
    }
}

#[test]
fn a_loaded_position_is_the_one_reached_by_playing_its_moves() {
    let mut loaded = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    let mut played = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    for (name, komi, handicap) in [
        ("gnugo_9x9_even.sgf", "7.5", None),
        ("gnugo_9x9_handicap3.sgf", "0.5", Some("C7 G7 C3")),
    ] {
        let file = record(name);
        let moves = sgf_moves(&std::fs::read_to_string(&file).unwrap());
        assert!(moves.len() > 40, "{name}: {moves:?}");
        for setup in ["boardsize 9", "clear_board", &format!("komi {komi}")] {
            assert_eq!(played.ask(setup), ["= "], "{setup}");
        }
        if let Some(stones) = handicap {
            assert_eq!(played.ask(&format!("set_free_handicap {stones}")), ["= "]);
        }
        for (i, m) in moves.iter().enumerate() {
            let answer = loaded.ask(&format!("loadsgf {file} {}", i + 1));
            assert_eq!(answer, ["= "], "{name} move {}", i + 1);
            assert_eq!(
                board(&mut loaded),
                board(&mut played),
                "{name} move {}",
                i + 1
            );
            let (colour, point) = m.split_at(1);
            let vertex = gtp_vertex(point.trim(), 9);
            let answer = played.ask(&format!("play {colour} {vertex}"));
            assert_eq!(answer, ["= "], "{name}: {m}");
        }
        assert_eq!(loaded.ask(&format!("loadsgf {file}")), ["= "]);
        assert_eq!(loaded.ask("showboard"), played.ask("showboard"));
        assert_eq!(loaded.ask("final_score"), played.ask("final_score"));
    }
}

/// The GTP vertex of an SGF point on a `size` board (`pass` for the empty point).
fn gtp_vertex(point: &str, size: usize) -> String {
    let bytes = point.as_bytes();
    if bytes.is_empty() {
        return "pass".into();
    }
    let column = b"ABCDEFGHJKLMNOPQRST"[usize::from(bytes[0] - b'a')];
    format!(
        "{}{}",
        char::from(column),
        size - usize::from(bytes[1] - b'a')
    )
}

#[test]
fn printsgf_gives_a_loaded_records_moves_back() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    for name in [
        "gnugo_7x7_game0.sgf",
        "gnugo_7x7_game2.sgf",
        "gnugo_7x7_game10.sgf",
        "gnugo_9x9_even.sgf",
        "gnugo_9x9_handicap3.sgf",
    ] {
        let file = record(name);
        let text = std::fs::read_to_string(&file).unwrap();
        assert_eq!(session.ask(&format!("loadsgf {file}")), ["= "], "{name}");
        let printed = session.ask("printsgf");
        let mut expected = sgf_moves(&text);
        if name.contains("handicap") {
            // Setup stones come back as moves, White passing between them.
            let setup = ["B cc", "W ", "B gc", "W ", "B cg"].map(String::from);
            expected.splice(0..0, setup);
        }
        assert_eq!(sgf_moves(&printed[0]), expected, "{name}");
        let size = if name.contains("7x7") {
            "SZ[7]"
        } else {
            "SZ[9]"
        };
        let komi = if name.contains("handicap") {
            "KM[0.5]"
        } else {
            "KM[7.5]"
        };
        assert!(
            printed[0].contains(size) && printed[0].contains(komi),
            "{printed:?}"
        );
        // GNU Go's random 7x7 games end with no dead stones, so the counts agree.
        if name.contains("7x7") {
            let result = text.split("RE[").nth(1).unwrap().split(']').next().unwrap();
            assert!(
                printed[0].contains(&format!("RE[{result}]")),
                "{name}: {printed:?}"
            );
        }
    }
}

#[test]
fn a_position_recorded_as_setup_stones_loads() {
    // GNU Go's printsgf: the final position of game 0 as AB and AW stones (and PL[W], which GTP
    // does not need: every command names its colour).
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    let file = record("gnugo_7x7_game0_position.sgf");
    assert_eq!(session.ask(&format!("loadsgf {file}")), ["= "]);
    let game = gnugo_game(0);
    assert_eq!(board(&mut session).0, game["final_board"].as_str().unwrap());
    assert_eq!(session.ask("play w pass"), ["= "]);
}

#[test]
fn bad_files_get_one_line_errors_and_leave_the_game_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    for command in ["boardsize 5", "play b C3", "play w D4"] {
        assert_eq!(session.ask(command), ["= "]);
    }
    let before = session.ask("showboard");
    let missing = dir.path().join("missing.sgf");
    let cases = [
        (missing.to_str().unwrap().to_string(), "? cannot load file"),
        (
            write("garbage.sgf", "not sgf at all ("),
            "? cannot load file: not an SGF Go record",
        ),
        (
            write("chess.sgf", "(;GM[3]SZ[8];B[aa])"),
            "? cannot load file: not an SGF Go record",
        ),
        (
            write("oblong.sgf", "(;GM[1]SZ[7:9];B[aa])"),
            "? cannot load file: the board 7x9 is not square",
        ),
        (
            write("off.sgf", "(;GM[1]SZ[5];B[hh])"),
            "? cannot load file: point hh is off the 5x5 board",
        ),
        (
            write("erase.sgf", "(;GM[1]SZ[5]AB[aa];AE[aa])"),
            "? cannot load file: AE (removed stones) is not supported",
        ),
        (
            write("twice.sgf", "(;GM[1]SZ[5];B[cc];W[cc])"),
            "? illegal move in file: w C3 (illegal move)",
        ),
        (
            write("toobig.sgf", "(;GM[1]SZ[27])"),
            "? cannot load file: board size 27 is outside 1 to 25",
        ),
    ];
    for (file, expected) in &cases {
        let answer = session.ask(&format!("loadsgf {file}"));
        assert_eq!(answer.len(), 1, "{answer:?}");
        assert!(answer[0].starts_with(expected), "{file}: {answer:?}");
        assert_eq!(session.ask("showboard"), before, "{file}");
    }
    let good = write("good.sgf", "(;GM[1]SZ[5]KM[0.5];B[cc])");
    assert_eq!(
        session.ask(&format!("loadsgf {good} x")),
        ["? move number not an integer"]
    );
    assert_eq!(session.ask("loadsgf"), ["? missing file name"]);
    // A size the player cannot take: the shipped 7x7 network.
    let mut network = Session::start(&["--game", "go", "--size", "7"]);
    let nine = record("gnugo_9x9_even.sgf");
    assert_eq!(
        network.ask(&format!("loadsgf {nine}")),
        ["? unacceptable size"]
    );
    let seven = record("gnugo_7x7_game0.sgf");
    assert_eq!(network.ask(&format!("loadsgf {seven} 5")), ["= "]);
    let mut tictactoe = Session::start(&["--game", "tictactoe", "--player", "random"]);
    assert_eq!(
        tictactoe.ask(&format!("loadsgf {seven}")),
        ["? unknown command"]
    );
}

#[test]
fn final_status_list_and_final_score_take_the_dead_off() {
    let dir = tempfile::tempdir().unwrap();
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=20"]);
    // Black's wall with six eyes round a white stone on C3 that cannot live.
    let dead = dir.path().join("dead.sgf");
    let wall = "AB[ba][da][ab][bb][cb][db][eb][ac][ec][ad][bd][cd][dd][ed][be][de]";
    std::fs::write(&dead, format!("(;GM[1]SZ[5]KM[0.5]{wall}AW[cc])")).unwrap();
    assert_eq!(session.ask(&format!("loadsgf {}", dead.display())), ["= "]);
    assert_eq!(session.ask("final_status_list dead"), ["= C3"]);
    assert_eq!(session.ask("final_status_list seki"), ["= "]);
    let alive = session.ask("final_status_list alive");
    assert_eq!(alive[0].split_whitespace().count(), 1 + 16, "{alive:?}");
    // The rules count the stone as it stands (B+20.5); players take it off.
    assert_eq!(session.ask("final_score"), ["= B+24.5"]);
    assert_eq!(session.ask("final_status_list"), ["? syntax error"]);
    // Two groups of one eye each sharing C3: seki, every stone.
    let seki = dir.path().join("seki.sgf");
    let black = "AB[ba][ca][ab][bb][cb][ac][bc][ad][bd][cd][ae][be][ce]";
    let white = "AW[da][db][eb][dc][ec][dd][ed][de][ee]";
    std::fs::write(&seki, format!("(;GM[1]SZ[5]KM[0.5]{black}{white})")).unwrap();
    assert_eq!(session.ask(&format!("loadsgf {}", seki.display())), ["= "]);
    let listed = session.ask("final_status_list seki");
    assert_eq!(listed[0].split_whitespace().count(), 1 + 22, "{listed:?}");
    assert_eq!(session.ask("final_status_list dead"), ["= "]);
    assert_eq!(session.ask("final_score"), ["= B+3.5"]);
}
