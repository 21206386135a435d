//! Results files: crash-safe appends, truncated tails, merging, tallies and resuming.

use std::io::Write;
use std::path::Path;

use rzero_arena::formats::records::{
    EndReason, GameRecord, Outcome, RecordError, Side, append, completed_indices, pairwise,
    read_all, read_merged,
};
use rzero_arena::statistics::elo::{EloOptions, fit_ratings};

/// Game `index` of match `m`: `a` against `b`, `a` moving first in even games.
fn record(m: &str, index: u64, a: &str, b: &str, outcome: Outcome) -> GameRecord {
    let first_mover = if index.is_multiple_of(2) {
        Side::A
    } else {
        Side::B
    };
    GameRecord {
        match_id: m.into(),
        game_index: index,
        game: "connect4".into(),
        config: serde_json::json!({ "rows": 6, "columns": 7 }),
        player_a: a.into(),
        player_b: b.into(),
        first_mover,
        opening: vec!["d".into()],
        moves: vec!["d".into(), "c".into(), "d".into()],
        outcome,
        score_a: outcome.score_for_a(first_mover),
        reason: EndReason::Normal,
        seconds_per_move: Some(0.5),
        counts: None,
    }
}

fn write_raw(path: &Path, bytes: &[u8]) {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .unwrap();
    f.write_all(bytes).unwrap();
}

#[test]
fn appended_records_read_back_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("results.jsonl");
    let games: Vec<_> = (0..3)
        .map(|i| record("m1", i, "mcts", "random", Outcome::Draw))
        .collect();
    for g in &games {
        append(&path, g).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 3);
    assert!(text.ends_with('\n'));
    let report = read_all(&path).unwrap();
    assert_eq!(
        (report.records, report.truncated.len(), report.duplicates),
        (games, 0, 0)
    );
}

#[test]
fn the_json_layout_is_stable() {
    let mut r = record("m", 1, "x", "y", Outcome::FirstMoverWin);
    r.reason = EndReason::IllegalMove {
        by: Side::A,
        r#move: "z9".into(),
    };
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["first_mover"], "b");
    assert_eq!(v["outcome"], "first_mover_win");
    assert_eq!(v["score_a"], 0.0);
    assert_eq!(
        v["reason"],
        serde_json::json!({ "kind": "illegal_move", "by": "a", "move": "z9" })
    );
    assert_eq!(v["config"]["columns"], 7);
}

#[test]
fn a_truncated_last_line_is_reported_then_repaired() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    append(&path, &record("m", 0, "a", "b", Outcome::FirstMoverWin)).unwrap();
    append(&path, &record("m", 1, "a", "b", Outcome::Draw)).unwrap();
    // A kill in the middle of writing game 2.
    let line = serde_json::to_string(&record("m", 2, "a", "b", Outcome::Draw)).unwrap();
    write_raw(&path, &line.as_bytes()[..line.len() / 2]);
    let report = read_all(&path).unwrap();
    assert_eq!(report.records.len(), 2);
    assert_eq!(report.truncated, vec![path.clone()]);
    // Resuming: the fragment is cut off before the next game goes in.
    append(&path, &record("m", 2, "a", "b", Outcome::SecondMoverWin)).unwrap();
    let report = read_all(&path).unwrap();
    assert_eq!((report.records.len(), report.truncated.len()), (3, 0));
    assert_eq!(report.records[2].outcome, Outcome::SecondMoverWin);
}

#[test]
fn an_unterminated_but_complete_line_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let line = serde_json::to_string(&record("m", 0, "a", "b", Outcome::Draw)).unwrap();
    write_raw(&path, line.as_bytes());
    assert_eq!(read_all(&path).unwrap().records.len(), 1);
    append(&path, &record("m", 1, "a", "b", Outcome::Draw)).unwrap();
    assert_eq!(read_all(&path).unwrap().records.len(), 2);
}

#[test]
fn a_corrupt_complete_line_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    append(&path, &record("m", 0, "a", "b", Outcome::Draw)).unwrap();
    write_raw(&path, b"{not json}\n");
    append(&path, &record("m", 1, "a", "b", Outcome::Draw)).unwrap();
    let err = read_all(&path).unwrap_err();
    assert!(matches!(err, RecordError::Corrupt { line: 2, .. }), "{err}");
    assert!(matches!(
        read_all(&dir.path().join("missing")),
        Err(RecordError::Io { .. })
    ));
}

#[test]
fn merged_files_keep_each_game_once() {
    let dir = tempfile::tempdir().unwrap();
    let (p1, p2) = (dir.path().join("1.jsonl"), dir.path().join("2.jsonl"));
    for i in 0..4 {
        append(&p1, &record("m", i, "a", "b", Outcome::Draw)).unwrap();
    }
    for i in 3..6 {
        append(&p2, &record("m", i, "a", "b", Outcome::Draw)).unwrap();
    }
    append(&p2, &record("other", 0, "a", "b", Outcome::Draw)).unwrap();
    let report = read_merged(&[&p1, &p2]).unwrap();
    assert_eq!((report.records.len(), report.duplicates), (7, 1));
    assert_eq!(completed_indices(&report.records, "m"), (0..6).collect());
    assert_eq!(completed_indices(&report.records, "other").len(), 1);
    assert!(completed_indices(&report.records, "none").is_empty());
}

#[test]
fn records_tally_into_pair_results_and_ratings() {
    // x vs y, colours alternating: x wins games 0-3 (as first and second mover), draws 4-5,
    // loses 6; games 5 and 6 list the players the other way round; self-play is ignored.
    let mut games: Vec<_> = (0..4)
        .map(|i: u64| {
            let outcome = if i.is_multiple_of(2) {
                Outcome::FirstMoverWin
            } else {
                Outcome::SecondMoverWin
            };
            record("m", i, "x", "y", outcome)
        })
        .collect();
    games.push(record("m", 4, "x", "y", Outcome::Draw));
    games.push(record("m", 5, "y", "x", Outcome::Draw));
    games.push(record("m", 6, "y", "x", Outcome::FirstMoverWin));
    games.push(record("m", 7, "x", "x", Outcome::FirstMoverWin));
    let table = pairwise(&games).unwrap();
    assert_eq!(table.len(), 1);
    let p = &table[0];
    assert_eq!(
        (p.a.as_str(), p.b.as_str(), p.a_wins, p.draws, p.a_losses),
        ("x", "y", 4, 2, 1)
    );
    // 5 points of 7 for x.
    let r = fit_ratings(
        &table,
        &EloOptions {
            anchor: Some("y".into()),
            ..Default::default()
        },
    );
    let x = r.unwrap().get("x").unwrap().elo;
    assert!((x - 400.0 * (5.0f64 / 2.0).log10()).abs() < 1e-6, "{x}");
}

#[test]
fn inconsistent_records_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.jsonl");
    let mut r = record("m", 0, "a", "b", Outcome::FirstMoverWin);
    r.score_a = 0.0;
    assert!(matches!(
        append(&path, &r),
        Err(RecordError::Invalid { .. })
    ));
    assert!(pairwise(&[r]).is_err());
    let mut r = record("m", 0, "a", "b", Outcome::Draw);
    r.seconds_per_move = Some(f64::NAN);
    assert!(matches!(
        append(&path, &r),
        Err(RecordError::Invalid { .. })
    ));
    assert!(!path.exists() || std::fs::read(&path).unwrap().is_empty());
}
