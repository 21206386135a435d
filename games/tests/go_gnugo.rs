//! Diff-tests the Go rules against games recorded through GNU Go 3.8 (see
//! data/go/README.md; the records are kept whole, gzip-compressed): the legal set before every move, the board and the capture counts
//! after it, the end of the game and the Tromp-Taylor area score. The liberty input planes are
//! checked against a live GNU Go's `countlib` along the same games.

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use flate2::read::GzDecoder;

use rzero_engine::{Game, Player, Status};
use rzero_games::go::{Go, GoConfig, GoInputs};
use serde::Deserialize;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/go");

#[derive(Deserialize)]
struct Record {
    game: usize,
    size: usize,
    komi: f32,
    moves: Vec<Move>,
    end_reason: String,
    final_board: String,
    final_captures: [u32; 2],
    tt_area: Area,
}

#[derive(Deserialize)]
struct Move {
    ply: usize,
    vertex: String,
    index: usize,
    legal_before: Vec<usize>,
    board_after: String,
    captures_after: [u32; 2],
}

#[derive(Deserialize)]
struct Area {
    black: u32,
    white: u32,
    score_black_minus_white: f32,
}

/// The records of `file`, failing with the file and line of a bad one.
fn records(file: &str) -> Vec<Record> {
    let path = format!("{DATA}/{file}.gz");
    let mut text = String::new();
    File::open(&path)
        .and_then(|f| GzDecoder::new(f).read_to_string(&mut text))
        .unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    text.lines()
        .enumerate()
        .map(|(line, json)| {
            serde_json::from_str(json)
                .unwrap_or_else(|e| panic!("{file} line {}: bad record: {e}", line + 1))
        })
        .collect()
}

/// Replays every game of `file`, failing with the file, game, ply and what differed.
fn replay_file(file: &str, superko: bool) {
    let records = records(file);
    for record in &records {
        if let Err(msg) = replay_game(record, superko) {
            panic!("{file}, game {}: {msg}", record.game);
        }
    }
    assert_eq!(records.len(), 200, "{file}: expected 200 games");
}

fn replay_game(record: &Record, superko: bool) -> Result<(), String> {
    let config = GoConfig {
        size: record.size,
        komi: record.komi,
        superko,
        ..GoConfig::default()
    };
    let mut go = Go::new(config);
    let pass = go.pass_action();
    let mut legal = Vec::new();
    for m in &record.moves {
        check_move(&go, m, &mut legal, pass).map_err(|e| format!("ply {}: {e}", m.ply))?;
        go.play(m.index);
        if go.board_string() != m.board_after {
            return Err(format!(
                "ply {} ({}): board\n  ours   {}\n  gnugo  {}",
                m.ply,
                m.vertex,
                go.board_string(),
                m.board_after
            ));
        }
        if go.captures() != m.captures_after {
            return Err(format!(
                "ply {} ({}): captures {:?}, gnugo {:?}",
                m.ply,
                m.vertex,
                go.captures(),
                m.captures_after
            ));
        }
    }
    check_end(&go, record)
}

/// Before a move: the game goes on, our legal set (pass excluded) is GNU Go's, the vertex parses.
fn check_move(go: &Go, m: &Move, legal: &mut Vec<usize>, pass: usize) -> Result<(), String> {
    if go.status().is_over() {
        return Err(format!("our game ended before {}", m.vertex));
    }
    go.legal_actions(legal);
    if legal.pop() != Some(pass) {
        return Err("pass is not the last legal action".into());
    }
    if *legal != m.legal_before {
        return Err(format!(
            "legal set\n  ours   {legal:?}\n  gnugo  {:?}",
            m.legal_before
        ));
    }
    match go.parse_action(&m.vertex) {
        Ok(a) if a == m.index => Ok(()),
        other => Err(format!(
            "vertex {} parsed as {other:?}, index {}",
            m.vertex, m.index
        )),
    }
}

/// After the last move: the game is over for the same reason, with the same board and score.
fn check_end(go: &Go, record: &Record) -> Result<(), String> {
    let reason = if go.passes_in_a_row() >= 2 {
        "two_passes"
    } else {
        "max_moves"
    };
    if !go.status().is_over() || reason != record.end_reason {
        return Err(format!(
            "end: status {:?} ({reason}), gnugo {}",
            go.status(),
            record.end_reason
        ));
    }
    if go.board_string() != record.final_board || go.captures() != record.final_captures {
        return Err("end: final board or captures differ".into());
    }
    let area = go.area_score();
    let want = (record.tt_area.black, record.tt_area.white);
    if area != want || go.score() != record.tt_area.score_black_minus_white {
        return Err(format!(
            "end: area {area:?} score {}, expected {want:?} score {}",
            go.score(),
            record.tt_area.score_black_minus_white
        ));
    }
    // The ownership and score heads' targets: each point's owner in the same count.
    let owners = go.final_ownership().ok_or("no final ownership")?;
    let count = |owner: i8| owners.iter().filter(|&&o| o == owner).count() as u32;
    let stones_own = record
        .final_board
        .chars()
        .zip(&owners)
        .all(|(c, &o)| match c {
            'X' => o == 1,
            'O' => o == -1,
            _ => true,
        });
    if owners.len() != record.size * record.size
        || !stones_own
        || (count(1), count(-1)) != want
        || go.final_score() != Some(record.tt_area.score_black_minus_white)
    {
        return Err(format!(
            "end: ownership counts {:?} and score {:?}, expected {want:?}",
            (count(1), count(-1)),
            go.final_score()
        ));
    }
    // The recorded score has a half-point komi, so its sign names the winner.
    let winner = if record.tt_area.score_black_minus_white > 0.0 {
        Player::First
    } else {
        Player::Second
    };
    if go.status() != Status::Won(winner) {
        return Err(format!(
            "end: status {:?}, expected {winner:?} to win",
            go.status()
        ));
    }
    Ok(())
}

#[test]
fn gnugo_5x5_positional_superko() {
    replay_file("go5x5_positional_superko.jsonl", true);
}

#[test]
fn gnugo_7x7_positional_superko() {
    replay_file("go7x7_positional_superko.jsonl", true);
}

#[test]
fn gnugo_5x5_simple_ko() {
    replay_file("go5x5_simple_ko.jsonl", false);
}

/// GNU Go over GTP, for questions the records do not answer.
struct GnuGo {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
}

impl GnuGo {
    fn start() -> GnuGo {
        let program = ["/usr/games/gnugo", "gnugo"]
            .into_iter()
            .find(|p| Command::new(p).arg("--version").output().is_ok())
            .expect("GNU Go is needed (apt-get install gnugo; .ci/run installs it)");
        let mut child = Command::new(program)
            .args(["--mode", "gtp"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("GNU Go starts");
        let input = child.stdin.take().expect("piped");
        let output = BufReader::new(child.stdout.take().expect("piped"));
        GnuGo {
            child,
            input,
            output,
        }
    }

    /// The answer to `command`, without its `= ` and blank line; panics on a GTP failure.
    fn ask(&mut self, command: &str) -> String {
        writeln!(self.input, "{command}").expect("GNU Go reads");
        let mut answer = String::new();
        loop {
            let mut line = String::new();
            self.output.read_line(&mut line).expect("GNU Go answers");
            if line.trim().is_empty() && !answer.is_empty() {
                break;
            }
            answer.push_str(&line);
        }
        let answer = answer.trim();
        match answer.strip_prefix('=') {
            Some(rest) => rest.trim().to_string(),
            None => panic!("GNU Go refused {command}: {answer}"),
        }
    }
}

impl Drop for GnuGo {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Planes before the liberty planes in the default encoding: 8 positions x 2 sides + colour.
const LIBERTY_PLANES_AT: usize = 17;

/// After every move of the first games of the 5x5 records, each stone's liberty plane (mover's
/// or opponent's, 1, 2 or 3+) is the one GNU Go's `countlib` names.
#[test]
fn liberty_planes_match_gnugo_countlib() {
    let mut gnugo = GnuGo::start();
    let mut stones = 0;
    for record in records("go5x5_positional_superko.jsonl").iter().take(20) {
        let config = GoConfig {
            size: record.size,
            komi: record.komi,
            inputs: GoInputs {
                liberties: true,
                ..GoInputs::default()
            },
            ..GoConfig::default()
        };
        let mut go = Go::new(config);
        gnugo.ask(&format!("boardsize {}", record.size));
        gnugo.ask("clear_board");
        let mut planes = vec![0.0; go.shape().len()];
        for m in &record.moves {
            let colour = if go.to_move() == Player::First {
                "b"
            } else {
                "w"
            };
            gnugo.ask(&format!("play {colour} {}", m.vertex));
            go.play(m.index);
            go.encode(&mut planes);
            let cells = record.size * record.size;
            for a in 0..cells {
                let Some(owner) = go.stone_at(a) else {
                    continue;
                };
                let libs: usize = gnugo
                    .ask(&format!("countlib {}", go.action_name(a)))
                    .parse()
                    .expect("countlib answers a number");
                let side = usize::from(owner != go.to_move());
                let plane = LIBERTY_PLANES_AT + 3 * side + libs.min(3) - 1;
                let set: Vec<usize> = (LIBERTY_PLANES_AT..LIBERTY_PLANES_AT + 6)
                    .filter(|p| planes[p * cells + a] == 1.0)
                    .collect();
                assert_eq!(
                    set,
                    [plane],
                    "game {} ply {}: {} has {libs} liberties",
                    record.game,
                    m.ply,
                    go.action_name(a)
                );
                stones += 1;
            }
        }
    }
    assert!(stones > 1000, "only {stones} stones checked");
}
