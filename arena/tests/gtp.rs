//! GTP both ways: `play --gtp` answers a scripted session exactly as GTP v2 says (ids,
//! malformed and unknown commands, illegal moves), our client plays our server, a match
//! against GNU Go on 5x5 completes, and GNU Go cleans up the dead stones before the count
//! (skipped when GNU Go is not installed).

use crate::support;

use rzero_arena::formats::records::{EndReason, count_agreement};
use rzero_arena::games::ArenaGame;
use rzero_arena::matches::run_match;
use rzero_engine::Game;
use rzero_games::go::{Go, GoConfig};
use rzero_games::tictactoe::TicTacToe;
use support::{GNUGO, have_gnugo, match_options, play, stdout};

/// Runs `play --gtp` with `args` on `script` and checks the whole output.
fn session(args: &[&str], script: &str, want: &str) {
    let mut all = vec!["--gtp"];
    all.extend(args);
    let result = play(&all, script);
    assert!(result.status.success(), "{}", support::stderr(&result));
    assert_eq!(stdout(&result), want);
}

/// The solver's reply is forced (X threatens b3), so the transcript does not depend on its seed.
#[test]
fn tictactoe_session_gets_exact_responses() {
    let script = "\
protocol_version
1 name
2 known_command genmove
known_command final_score
3 frobnicate
# a comment line

4 play b b2
5 play b a1
6 play w z9
7 play x a1
8 play w
play w a1
play b b1
9 genmove w
showboard
10 undo
undo
undo
undo
undo
11 boardsize 4
12 boardsize 3
komi 6.5
13 quit
genmove b
";
    let want = "\
= 2

=1 rzero

=2 true

= false

?3 unknown command

=4 \n\n\
?5 illegal move

?6 invalid coordinate

?7 invalid color

?8 invalid coordinate

= \n\n\
= \n\n\
=9 b3

= \n3  . O .
2  . X .
1  O X .
   a b c

=10 \n\n\
= \n\n\
= \n\n\
= \n\n\
? cannot undo

?11 unacceptable size

=12 \n\n\
= \n\n\
=13 \n\n";
    session(
        &["--game", "tictactoe", "--player", "solver:seed=1"],
        script,
        want,
    );
}

#[test]
fn connect4_and_go_use_their_own_notation() {
    let script = "play b 4\nplay w 4\nplay b 8\ngenmove b\nknown_command final_score\nquit\n";
    let engine = ["--gtp", "--game", "connect4", "--player", "mcts:sims=200"];
    let result = play(&engine, script);
    let text = stdout(&result);
    let replies: Vec<&str> = text.split("\n\n").collect();
    assert_eq!(replies[..3], ["= ", "= ", "? invalid coordinate"], "{text}");
    let columns = ["= 1", "= 2", "= 3", "= 4", "= 5", "= 6", "= 7"];
    assert!(columns.contains(&replies[3]), "{text}");
    assert_eq!(replies[4], "= false");
    let script = "boardsize 5\nkomi 0.5\nplay b C3\nplay w pass\nplay b pass\n\
                  final_score\ngenmove w\nplay w D4\nundo\nfinal_score\nquit\n";
    let replies = answers("go", script);
    // After two passes the game is over: genmove passes, play is illegal.
    assert_eq!(replies[5], "= B+24.5");
    assert_eq!(replies[6], "= pass");
    assert_eq!(replies[7], "? illegal move");
    // Undo reopens the game: the board still scores as before.
    assert_eq!(replies[8..10], ["= ".to_string(), "= B+24.5".to_string()]);
}

/// GTP lets a controller move either colour at any time (handicap stones): in Go that reads as a
/// pass by the other colour, refused where that pass would end the game, and undone with the move.
#[test]
fn out_of_turn_moves_imply_a_pass_in_go_only() {
    let script = "boardsize 5\nkomi 0.5\nplay b C3\nplay b B2\nfinal_score\nplay w pass\n\
                  play w D4\nundo\nundo\nfinal_score\nplay w D4\ngenmove w\nquit\n";
    let go = answers("go", script);
    let illegal = "? illegal move";
    let want = [
        "= ", "= ", "= ", "= ", "= B+24.5", "= ", illegal, "= ", "= ",
    ];
    assert_eq!(go[..9], want, "{go:?}");
    // Both undos leave C3 alone on the board, white to move.
    assert_eq!(go[9..11], ["= B+24.5", "= "], "{go:?}");
    assert!(go[11].starts_with("= ") && go[11] != "= resign", "{go:?}");
    let connect4 = answers("connect4", "play b 4\nplay b 5\ngenmove b\nquit\n");
    assert_eq!(connect4[..3], ["= ", illegal, illegal], "{connect4:?}");
}

/// The responses of `play --gtp --game GAME --player random` to `script`.
fn answers(game: &str, script: &str) -> Vec<String> {
    let result = play(&["--gtp", "--game", game, "--player", "random"], script);
    stdout(&result).split("\n\n").map(String::from).collect()
}

#[test]
fn our_client_plays_our_server() {
    let dir = tempfile::tempdir().unwrap();
    let server = format!(
        "gtp:{} --gtp --game tictactoe --player solver",
        env!("CARGO_BIN_EXE_play")
    );
    let out = dir.path().join("self.jsonl");
    let options = match_options(&[&server, "random"], 6, &out);
    let report = run_match(&TicTacToe::default(), &options).unwrap_or_else(|e| panic!("{e}"));
    for r in &report.records {
        assert_eq!(r.reason, EndReason::Normal, "{r:?}");
        assert!(r.score_a >= 0.5, "the solver behind GTP never loses: {r:?}");
    }
}

#[test]
fn a_match_against_gnugo_on_5x5_completes() {
    if !have_gnugo() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let gnugo = gnugo_level_1();
    let out = dir.path().join("gnugo.jsonl");
    let mut options = match_options(&["mcts:sims=300", &gnugo], 2, &out);
    options.concurrency = 2;
    let start = Go::new(GoConfig {
        komi: 0.5,
        ..GoConfig::with_size(5)
    });
    let report = run_match(&start, &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.records.len(), 2);
    for r in &report.records {
        assert_eq!(r.reason, EndReason::Normal, "{r:?}");
        let sgf = rzero_arena::matches::sgf_path(&out, &r.match_id, r.game_index);
        let text = std::fs::read_to_string(&sgf).unwrap();
        assert!(text.starts_with("(;FF[4]GM[1]SZ[5]KM[0.5]"), "{text}");
        assert_eq!(
            text.matches(";B[").count() + text.matches(";W[").count(),
            r.moves.len()
        );
        // Played out: counted by the rules (which decided the game), by rzero's final_score
        // and by GNU Go's.
        let counts = r.counts.as_ref().expect("a game played out has its counts");
        assert!(text.contains(&format!("RE[{}]", counts.rules)), "{text}");
        let gnugo = counts.engine.as_deref().expect("GNU Go's final_score");
        for score in [&counts.rules, &counts.estimate, gnugo] {
            let is_score = score == "0" || score.starts_with("B+") || score.starts_with("W+");
            assert!(is_score, "{counts:?}");
        }
    }
    assert!(
        count_agreement(&report.records)
            .unwrap()
            .starts_with("counts of 2 games")
    );
}

/// GNU Go passes with its opponent's dead stones on the board, which the rules' count takes for
/// alive. The match then resumes before the two passes for GNU Go to capture them
/// (`kgs-genmove_cleanup`): afterwards the rules' count names GNU Go's winner, and gives its
/// score exactly where no stones live in seki. The seeded games include ones where the first
/// passes left the rules and GNU Go naming different winners.
#[test]
fn gnugo_cleans_up_dead_stones_before_the_count() {
    if !have_gnugo() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let gnugo = gnugo_level_1();
    let az = concat!("az:", env!("CARGO_MANIFEST_DIR"), "/models/go7:sims=50");
    let out = dir.path().join("cleanup.jsonl");
    let mut options = match_options(&[az, &gnugo], CLEANUP_GAMES, &out);
    options.openings = 4;
    options.concurrency = 2;
    let start = Go::new(GoConfig::with_size(7));
    let report = run_match(&start, &options).unwrap_or_else(|e| panic!("{e}"));
    let winner = |score: &str| score.chars().next();
    let mut disputes = 0;
    for r in &report.records {
        let counts = r.counts.as_ref().expect("played out");
        let gnugo = counts.engine.as_deref().expect("GNU Go's final_score");
        let passed = counts
            .cleanup
            .expect("GNU Go cleans up every game played out");
        let first_count = replay(&start, &r.moves[..passed]).rules_score().unwrap();
        disputes += usize::from(winner(&first_count) != winner(gnugo));
        assert_eq!(winner(&counts.rules), winner(gnugo), "{r:?}");
        let end = replay(&start, &r.moves);
        assert_eq!(end.rules_score().as_ref(), Some(&counts.rules));
        if end.scored_end(0, None).unwrap().seki.is_empty() {
            assert_eq!(counts.rules, gnugo, "{r:?}");
        }
    }
    assert!(
        disputes > 0,
        "no game needed its cleanup: {:?}",
        report.records
    );
}

/// GNU Go at level 1 under area scoring and positional superko, as docs/arena.md's measurement.
fn gnugo_level_1() -> String {
    format!("gtp:{GNUGO} --mode gtp --chinese-rules --positional-superko --level 1")
}

/// Games of [`gnugo_cleans_up_dead_stones_before_the_count`].
const CLEANUP_GAMES: u64 = 6;

/// `start` after `moves`.
fn replay(start: &Go, moves: &[String]) -> Go {
    let mut game = start.clone();
    for name in moves {
        game.play(game.parse_action(name).unwrap());
    }
    game
}

#[test]
fn a_network_refuses_a_board_size_it_was_not_trained_for() {
    let dir = tempfile::tempdir().unwrap();
    let start = Go::new(GoConfig::with_size(5));
    support::checkpoint(&start, dir.path(), 3, 0);
    let spec = format!("az:{}:sims=8", dir.path().display());
    let script = "boardsize 7\nboardsize 5\ngenmove b\nquit\n";
    let result = play(
        &["--gtp", "--game", "go", "--size", "5", "--player", &spec],
        script,
    );
    let replies: Vec<String> = stdout(&result).split("\n\n").map(String::from).collect();
    assert_eq!(
        replies[..2],
        ["? unacceptable size".to_string(), "= ".to_string()]
    );
    let vertex = replies[2].strip_prefix("= ").unwrap();
    assert!(start.parse_action(vertex).is_ok(), "{vertex}");
}
