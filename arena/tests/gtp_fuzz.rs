//! GTP input that is not what a controller should send: the line preprocessor against GTP v2's
//! own rules (written out again here, independently), and the real `play --gtp` fed arbitrary
//! bytes mixed with real commands: it answers every command, `?` where it cannot parse one, with
//! the command's id, and exits 0 on `quit` and at the end of the input. The other way round, our
//! client reads arbitrary bytes from an engine and fails with one line.

use std::io::Write;
use std::process::{Command, Stdio};

use proptest::prelude::*;
use rzero_arena::gtp::client::GtpPlayer;
use rzero_arena::gtp::protocol::{lossy_lines, parse_command, parse_reply, response};

/// GTP v2 section 3.1, step by step, for one line (LF ends lines): control characters (values
/// 0-31 and 127) other than HT removed, HT converted to space, everything after `#` discarded;
/// then the words, with a leading integer as the id. `None` for a line empty after that.
fn reference(line: &str) -> Option<(Option<String>, Vec<String>)> {
    let kept: String = line
        .chars()
        .filter(|&c| c == '\t' || (c >= ' ' && c != '\x7f'))
        .map(|c| if c == '\t' { ' ' } else { c })
        .collect();
    let before_comment = match kept.find('#') {
        Some(at) => &kept[..at],
        None => &kept[..],
    };
    let mut words: Vec<String> = before_comment
        .split(' ')
        .filter(|w| !w.is_empty())
        .map(String::from)
        .collect();
    if words.is_empty() {
        return None;
    }
    let id = if words[0].chars().all(|c| c.is_ascii_digit()) {
        Some(words.remove(0))
    } else {
        None
    };
    Some((id, words))
}

/// The lines a GTP engine reads from `bytes`: split at LF, each decoded lossily.
fn reference_lines(bytes: &[u8]) -> Vec<String> {
    let mut lines: Vec<&[u8]> = bytes.split(|&b| b == b'\n').collect();
    if lines.last().is_some_and(|l| l.is_empty()) {
        lines.pop();
    }
    lines
        .iter()
        .map(|l| String::from_utf8_lossy(l.strip_suffix(b"\r").unwrap_or(l)).into_owned())
        .collect()
}

/// The commands real controllers send, some with bad arguments.
const COMMANDS: &[&str] = &[
    "protocol_version",
    "name",
    "version",
    "list_commands",
    "known_command play",
    "known_command",
    "boardsize 5",
    "boardsize 3",
    "boardsize 0",
    "boardsize 99999999999999999999",
    "boardsize x",
    "clear_board",
    "komi 5.5",
    "komi inf",
    "komi NaN",
    "komi -1e39",
    "play b a1",
    "play w 4",
    "play b C3",
    "play w pass",
    "play b",
    "play",
    "play x a1",
    "genmove b",
    "genmove w",
    "genmove",
    "undo",
    "showboard",
    "final_score",
    "time_settings 60 5 1",
    "time_settings inf 0 0",
    "time_settings 1e308 1e308 1",
    "time_settings NaN 1 1",
    "time_left b 1e300 1",
    "time_left w inf 0",
    "time_left b -5 0",
    "lz-analyze 1",
    "kata-analyze b 1 ownership true",
    "genmove_analyze w 1",
    "lz-analyze 1 avoid",
    "fixed_handicap 2",
    "set_free_handicap C3 A1",
    "printsgf",
    "kgs-time_settings byoyomi 1 1 1",
    "frobnicate",
    "quit",
];

/// What may follow a command: nothing, CR, a tab, a comment, a control character, bad UTF-8.
const EXTRAS: &[&[u8]] = &[b"", b"\r", b"\t", b" # note", b"\x01", b"\xff\xfe"];

/// One input line: a real command (with an id, tabs, a comment, CR or stray bytes around it) or
/// arbitrary bytes.
fn line() -> impl Strategy<Value = Vec<u8>> {
    let command = (
        prop::sample::select(COMMANDS),
        prop::option::of(0u32..1000),
        prop::sample::select(EXTRAS),
    )
        .prop_map(|(command, id, extra)| {
            let mut bytes = id.map(|i| format!("{i} ")).unwrap_or_default().into_bytes();
            bytes.extend(command.replace(' ', "\t ").as_bytes());
            bytes.extend(extra);
            bytes
        });
    let noise = prop::collection::vec(any::<u8>(), 0..40);
    prop_oneof![3 => command, 1 => noise]
}

/// A whole input: lines joined by LF, with or without a final LF.
fn input() -> impl Strategy<Value = Vec<u8>> {
    (prop::collection::vec(line(), 0..30), any::<bool>()).prop_map(|(lines, final_lf)| {
        let mut bytes = lines.join(&b'\n');
        if final_lf {
            bytes.push(b'\n');
        }
        bytes
    })
}

/// Runs `play --gtp` on `game` with a fast rollout player (it takes the clock's time per move),
/// feeding `input` from a thread (the server may stop reading at `quit`); returns whether it
/// exited 0, its stdout and its stderr.
fn serve(game: &str, input: Vec<u8>) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_play"))
        .args(["--gtp", "--game", game, "--player", "mcts:sims=30"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let text = |b: &[u8]| String::from_utf8(b.to_vec()).expect("the server writes UTF-8");
    (out.status.success(), text(&out.stdout), text(&out.stderr))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn commands_are_preprocessed_as_gtp_says(text in "[a-z0-9 #\t\r\x00-\x09\x0b-\x1f\x7f\u{80}-\u{a0}é]{0,40}") {
        let got = parse_command(&text).map(|c| {
            let mut words = vec![c.name];
            words.extend(c.args);
            (c.id, words)
        });
        let want = reference(&text).map(|(id, words)| match (id, words) {
            // An id alone is a command without a name.
            (Some(id), words) if words.is_empty() => (Some(id), vec![String::new()]),
            other => other,
        });
        prop_assert_eq!(got, want);
    }

    #[test]
    fn arbitrary_bytes_are_read_as_lossy_lines(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let got: Vec<String> = lossy_lines(&bytes[..]).map(Result::unwrap).collect();
        prop_assert_eq!(got, reference_lines(&bytes));
    }

    #[test]
    fn any_engine_reply_parses_or_is_refused(lines in prop::collection::vec(any::<String>(), 0..4)) {
        if let Some(reply) = parse_reply(&lines) {
            let mark = if reply.ok { '=' } else { '?' };
            prop_assert!(lines[0].starts_with(mark), "{:?}", lines);
        }
    }

    #[test]
    fn responses_are_one_block_ending_in_a_blank_line(text in "[a-z\n ]{0,30}", ok: bool) {
        let block = response(Some("7"), ok, &text);
        let mark = if ok { "=7 " } else { "?7 " };
        prop_assert!(block.starts_with(mark), "{:?}", block);
        prop_assert!(block.ends_with("\n\n"));
        prop_assert!(!block[..block.len() - 2].contains("\n\n"), "{:?}", block);
    }
}

proptest! {
    // Each case starts the binary: fewer cases, still every command and game.
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn the_server_answers_every_command_and_exits_cleanly(
        game in prop::sample::select(&["tictactoe", "connect4", "go"][..]),
        bytes in input(),
    ) {
        let mut expected = Vec::new();
        for line in reference_lines(&bytes) {
            let Some((id, words)) = reference(&line) else { continue };
            let quit = words.first().is_some_and(|w| w == "quit");
            expected.push(id);
            if quit {
                break;
            }
        }
        let (ok, out, err) = serve(game, bytes);
        prop_assert!(ok, "exit status: {}", err);
        prop_assert!(!err.contains("panicked"), "{}", err);
        let answers: Vec<&str> = out.split_terminator("\n\n").collect();
        prop_assert!(out.is_empty() || out.ends_with("\n\n"), "{:?}", out);
        prop_assert_eq!(answers.len(), expected.len(), "{}", out);
        for (answer, id) in answers.iter().zip(&expected) {
            let id = id.as_deref().unwrap_or("");
            let ok = answer.starts_with(&format!("={id} "));
            prop_assert!(ok || answer.starts_with(&format!("?{id} ")), "{:?} for id {}", answer, id);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// An "engine" that writes `bytes` whatever it is asked: starting it (protocol_version,
    /// list_commands) fails with one line unless the bytes happen to answer both.
    #[test]
    fn an_engine_writing_arbitrary_bytes_fails_in_one_line(
        bytes in prop_oneof![
            prop::collection::vec(any::<u8>(), 0..200),
            Just(b"= 2\n\n= genmove\n\xff\n\n".to_vec()),
            Just(b"=1 2\r\n\r\n?\n\n".to_vec()),
        ],
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out");
        std::fs::write(&path, &bytes).unwrap();
        let command = ["cat".to_string(), path.display().to_string()];
        if let Err(e) = GtpPlayer::start("fake", &command, None) {
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
        }
    }
}

/// The case from the issue: bytes that are not UTF-8 used to end the engine.
#[test]
fn invalid_utf8_gets_an_answer_and_the_session_goes_on() {
    let input = b"1 name\n2 \xff\xfe\xfd\n3 play b \xc3\n4 protocol_version\r\n".to_vec();
    let (ok, out, err) = serve("tictactoe", input);
    assert!(ok, "{err}");
    assert_eq!(
        out,
        "=1 rzero\n\n?2 unknown command\n\n?3 invalid coordinate\n\n=4 2\n\n"
    );
}

/// Clocks no game has (an overflowing per-move time, infinity, NaN) are refused or capped, and
/// the engine still moves.
#[test]
fn absurd_clocks_are_refused_or_capped() {
    let input = b"time_settings 1e308 1e308 1\ngenmove b\ntime_left w 1e300 1\ngenmove w\n\
                  time_settings inf 1 1\ntime_settings NaN 1 1\ntime_left b nan 0\n";
    let (ok, out, err) = serve("tictactoe", input.to_vec());
    assert!(ok, "{err}");
    let answers: Vec<&str> = out.split_terminator("\n\n").collect();
    assert_eq!(answers.len(), 7, "{out}");
    assert!(
        answers[1].starts_with("= ") && answers[3].starts_with("= "),
        "{out}"
    );
    assert_eq!(answers[4..], ["? syntax error"; 3], "{out}");
}
