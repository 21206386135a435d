//! Matches through the arena's runner: tic-tac-toe facts (perfect play draws; the perfect player
//! never loses), resuming, concurrency, openings, the SPRT and failing external engines.

use std::collections::BTreeSet;

use crate::support::{fake_engine, match_options};
use rzero_arena::formats::records::{EndReason, GameRecord, Outcome, Side};
use rzero_arena::matches::{MatchReport, SprtOptions, run_match};
use rzero_arena::statistics::sprt::SprtStatus;
use rzero_engine::Game;
use rzero_games::connect4::Connect4;
use rzero_games::tictactoe::TicTacToe;

fn play_ttt(options: &rzero_arena::matches::MatchOptions) -> MatchReport {
    run_match(&TicTacToe::default(), options).unwrap_or_else(|e| panic!("{e}"))
}

/// Replays a record's moves and checks they are legal and end as recorded.
fn replay<G: Game + Default>(r: &GameRecord) {
    let mut game = G::default();
    for m in &r.moves {
        let a = rzero_engine::parse_legal(&game, m).unwrap_or_else(|e| panic!("{m}: {e}"));
        game.play(a);
    }
    if r.reason == EndReason::Normal {
        let want = match r.outcome {
            Outcome::FirstMoverWin => rzero_engine::Status::Won(rzero_engine::Player::First),
            Outcome::SecondMoverWin => rzero_engine::Status::Won(rzero_engine::Player::Second),
            Outcome::Draw => rzero_engine::Status::Draw,
        };
        assert_eq!(game.status(), want, "{r:?}");
    }
}

#[test]
fn perfect_play_draws_against_strong_uct_and_never_loses_to_random() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ttt.jsonl");
    let report = play_ttt(&match_options(&["solver", "mcts:sims=2000"], 40, &out));
    assert_eq!(report.played, 40);
    for r in &report.records {
        assert_eq!(r.outcome, Outcome::Draw, "{r:?}");
        replay::<TicTacToe>(r);
    }
    let a_first = report.records.iter().filter(|r| r.first_mover == Side::A);
    assert_eq!(a_first.count(), 20, "colours alternate");
    let out = dir.path().join("random.jsonl");
    let report = play_ttt(&match_options(&["solver", "random"], 200, &out));
    assert!(report.records.iter().all(|r| r.score_a >= 0.5));
    let wins = report.records.iter().filter(|r| r.score_a == 1.0).count();
    assert!(wins > 150, "solver beats random nearly always: {wins}/200");
}

#[test]
fn a_match_resumes_and_extends_without_replaying() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.jsonl");
    let mut options = match_options(&["mcts:sims=50", "random", "solver"], 4, &out);
    let first = play_ttt(&options);
    assert_eq!((first.played, first.skipped), (12, 0));
    // Cut the last record in half, as a kill during the append would.
    let text = std::fs::read_to_string(&out).unwrap();
    std::fs::write(&out, &text[..text.len() - 40]).unwrap();
    options.games = 6;
    options.concurrency = 2;
    let again = play_ttt(&options);
    assert_eq!((again.played, again.skipped), (7, 11));
    let indices: BTreeSet<u64> = again.records.iter().map(|r| r.game_index).collect();
    assert_eq!(indices, (0..18).collect(), "every game once");
    assert_eq!(again.match_id, first.match_id);
    let done = play_ttt(&options);
    assert_eq!((done.played, done.skipped), (0, 18));
}

#[test]
fn pairs_share_their_random_opening_with_colours_swapped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.jsonl");
    let mut options = match_options(&["mcts:sims=20", "random"], 8, &out);
    options.openings = 3;
    let report = run_match(&Connect4::default(), &options).unwrap();
    let mut records = report.records.clone();
    records.sort_by_key(|r| r.game_index);
    for pair in records.chunks(2) {
        assert_eq!(pair[0].opening.len(), 3);
        assert_eq!(pair[0].opening, pair[1].opening);
        assert_eq!(pair[0].moves[..3], pair[0].opening[..]);
        assert_eq!(
            (pair[0].first_mover, pair[1].first_mover),
            (Side::A, Side::B)
        );
        replay::<Connect4>(&pair[0]);
    }
    assert_ne!(records[0].opening, records[2].opening, "pairs differ");
}

#[test]
fn sprt_stops_once_decided_and_stays_put_on_identical_results() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.jsonl");
    let mut options = match_options(&["mcts:sims=30", "random"], 400, &out);
    options.sprt = Some(SprtOptions::parse("0,100", false).unwrap());
    let report = play_ttt(&options);
    let sprt = report.sprt.unwrap();
    assert_eq!(sprt.status, SprtStatus::AcceptH1, "{}", sprt.line());
    assert!(sprt.llr >= sprt.bounds.1);
    assert!(report.played < 400, "stopped early: {}", report.played);
    // All wins: the variance is zero, the LLR stays 0 and the cap ends the match.
    let out = dir.path().join("cap.jsonl");
    let mut options = match_options(&["mcts:sims=300", "random"], 20, &out);
    options.sprt = Some(SprtOptions::parse("0,50,0.05,0.05", false).unwrap());
    let report = run_match(&Connect4::default(), &options).unwrap();
    let sprt = report.sprt.unwrap();
    assert_eq!(
        (sprt.status, sprt.llr, sprt.samples),
        (SprtStatus::Continue, 0.0, 10)
    );
    assert!(sprt.line().contains("game cap"));
}

#[test]
fn failing_external_engines_lose_with_the_reason_and_the_match_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("badvertex.sh", r#"printf '=%s z9\n\n' "$id""#, "z9"),
        ("corner.sh", r#"printf '=%s a1\n\n' "$id""#, "a1"),
        ("crash.sh", "exit 3", ""),
        ("resign.sh", r#"printf '=%s resign\n\n' "$id""#, ""),
    ];
    for (name, genmove, vertex) in cases {
        let engine = fake_engine(dir.path(), name, genmove);
        let out = dir.path().join(format!("{name}.jsonl"));
        let report = play_ttt(&match_options(&[&engine, "solver"], 4, &out));
        assert_eq!(report.records.len(), 4, "{name}: the match goes on");
        for r in &report.records {
            assert_eq!(r.score_a, 0.0, "{name}: the engine loses {r:?}");
            let by = Side::A;
            let want = match name {
                "crash.sh" => matches!(&r.reason, EndReason::Crash { by: b, message }
                    if *b == by && message.contains("exited")),
                "resign.sh" => r.reason == EndReason::Resignation { by },
                // a1 is legal once: the engine loses when it repeats it.
                _ => {
                    r.reason
                        == EndReason::IllegalMove {
                            by,
                            r#move: vertex.into(),
                        }
                }
            };
            assert!(want, "{name}: {:?}", r.reason);
        }
    }
    let slow = fake_engine(dir.path(), "slow.sh", "sleep 30");
    let out = dir.path().join("slow.jsonl");
    let spec = slow.replacen("gtp:", "gtp:time=0.2:", 1);
    let report = play_ttt(&match_options(&[&spec, "random"], 1, &out));
    assert_eq!(report.records[0].reason, EndReason::Time { by: Side::A });
    assert_eq!(report.records[0].seconds_per_move, Some(0.2));
}
