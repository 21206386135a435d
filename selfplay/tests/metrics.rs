//! Metrics: JSON lines survive a torn last line, the CSV matches them, and charts are drawn.

use crate::common;

use std::fs;
use std::io::Write;

use rzero_engine::report::plot;
use rzero_engine::run::metrics::{self, COLUMNS, IterationMetrics};

fn record(iteration: u64) -> IterationMetrics {
    let i = iteration as f64;
    IterationMetrics {
        iteration,
        iteration_seconds: 10.0,
        selfplay_seconds: Some(7.0),
        train_seconds: Some(2.5),
        eval_seconds: Some(0.5 * (iteration % 2) as f64),
        wall_seconds: 10.0 * (i + 1.0),
        core_hours: 2.0 * 10.0 * (i + 1.0) / 3600.0,
        games: 100,
        samples: 900 + iteration,
        games_per_second: 10.0,
        samples_per_second: 90.0,
        mean_game_length: 30.5,
        first_wins: 50,
        second_wins: 30,
        draws: 20,
        learning_rate: Some(0.001),
        loss_total: Some(3.0 / (i + 1.0)),
        loss_value: Some(1.0 / (i + 1.0)),
        loss_policy: Some(2.0 / (i + 1.0)),
        policy_entropy: Some(1.5),
        value_accuracy: Some(0.5 + 0.01 * i),
        mean_batch_size: Some(31.5),
        forward_share: Some(0.8),
        score_vs_previous: (iteration % 2 == 1).then_some(0.55),
        score_vs_uct: (iteration % 2 == 1).then_some(0.1 * i),
        solver_optimal_share: None,
        accepted: (iteration % 2 == 1).then_some(true),
        elo: (iteration % 2 == 1).then_some(40.0 * i),
        ..IterationMetrics::default()
    }
}

/// Parses the CSV back into rows of cells (none of ours contain commas or quotes).
fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn a_torn_last_line_is_skipped_and_the_csv_matches() {
    let dir = common::tempdir();
    let (jsonl, csv) = (
        dir.path().join("metrics.jsonl"),
        dir.path().join("metrics.csv"),
    );
    for i in 0..4 {
        metrics::append(&jsonl, &record(i)).unwrap();
    }
    // A process killed mid-append: half a record, no newline.
    let full = serde_json::to_string(&record(4)).unwrap();
    let mut file = fs::OpenOptions::new().append(true).open(&jsonl).unwrap();
    file.write_all(&full.as_bytes()[..full.len() / 2]).unwrap();
    drop(file);
    let records = metrics::sync_csv(&jsonl, &csv).unwrap();
    assert_eq!(records, (0..4).map(record).collect::<Vec<_>>());
    let rows = csv_rows(&fs::read_to_string(&csv).unwrap());
    assert_eq!(rows[0], COLUMNS);
    assert_eq!(rows.len(), 5);
    for (row, r) in rows[1..].iter().zip(&records) {
        assert_eq!(row.len(), COLUMNS.len());
        let cell = |name: &str| &row[COLUMNS.iter().position(|c| *c == name).unwrap()];
        assert_eq!(cell("iteration").parse::<u64>().unwrap(), r.iteration);
        assert_eq!(cell("samples").parse::<u64>().unwrap(), r.samples);
        assert_eq!(
            cell("loss_total").parse::<f64>().unwrap(),
            r.loss_total.unwrap()
        );
        assert_eq!(cell("core_hours").parse::<f64>().unwrap(), r.core_hours);
        match r.elo {
            Some(elo) => assert_eq!(cell("elo").parse::<f64>().unwrap(), elo),
            None => assert_eq!(cell("elo"), ""),
        }
        assert_eq!(cell("solver_optimal_share"), "");
    }
    // The next append cuts the torn line off first.
    metrics::append(&jsonl, &record(4)).unwrap();
    assert_eq!(metrics::read(&jsonl).unwrap().len(), 5);
    assert!(
        fs::read_to_string(&jsonl)
            .unwrap()
            .lines()
            .all(|l| l.ends_with('}'))
    );
}

#[test]
fn a_redone_iteration_keeps_its_last_record() {
    let dir = common::tempdir();
    let jsonl = dir.path().join("metrics.jsonl");
    for (i, games) in [(0, 10), (1, 11), (2, 12), (1, 21), (2, 22), (2, 999)] {
        let mut r = record(i);
        r.games = games;
        metrics::append(&jsonl, &r).unwrap();
    }
    let records = metrics::read(&jsonl).unwrap();
    let iterations: Vec<u64> = records.iter().map(|r| r.iteration).collect();
    assert_eq!(iterations, [0, 1, 2]);
    let games: Vec<u64> = records.iter().map(|r| r.games).collect();
    assert_eq!(games, [10, 21, 999]);
}

#[test]
fn a_damaged_complete_line_is_an_error_with_its_number() {
    let dir = common::tempdir();
    let jsonl = dir.path().join("metrics.jsonl");
    metrics::append(&jsonl, &record(0)).unwrap();
    let mut file = fs::OpenOptions::new().append(true).open(&jsonl).unwrap();
    file.write_all(b"{\"iteration\": oops}\n").unwrap();
    drop(file);
    metrics::append(&jsonl, &record(1)).unwrap();
    let err = metrics::read(&jsonl).unwrap_err().to_string();
    assert!(err.contains("metrics.jsonl:2:"), "{err}");
    assert!(
        metrics::read(&dir.path().join("none.jsonl"))
            .unwrap()
            .is_empty()
    );
}

/// The width and height in a PNG's IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (be(16), be(20))
}

#[test]
fn plots_are_written_as_png() {
    let dir = common::tempdir();
    let records: Vec<IterationMetrics> = (0..12).map(record).collect();
    let files = plot::plot_records(&records, &dir.path().join("plots")).unwrap();
    let names: Vec<_> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_owned())
        .collect();
    assert_eq!(names, ["losses.png", "strength.png"]);
    let sizes: Vec<_> = files
        .iter()
        .map(|f| png_size(&fs::read(f).unwrap()))
        .collect();
    assert_eq!(sizes, [(1000, 600), (1400, 1000)]);
    // Only the charts remain: the temporary files were renamed over them.
    assert_eq!(fs::read_dir(dir.path().join("plots")).unwrap().count(), 2);
    // A run with one record and no evaluation yet still plots.
    let mut first = record(0);
    first.loss_total = None;
    plot::plot_records(&[first], &dir.path().join("plots")).unwrap();
}
