//! End to end through the real `selfplay` binary: a tiny tic-tac-toe run is killed (SIGKILL)
//! once its first checkpoint is in place, resumed with `selfplay resume`, and finishes with complete
//! metrics and checkpoints; the run directory refuses another game. A run that trains beside
//! self-play trains each iteration on the samples up to the one before, also after a resume.

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rzero_engine::network::checkpoint;
use rzero_engine::run::RunDir;
use rzero_engine::run::metrics;

const ITERATIONS: u64 = 4;

fn selfplay() -> Command {
    Command::new(env!("CARGO_BIN_EXE_selfplay"))
}

/// Runs `command` to its end and checks that it succeeded.
fn succeeds(command: &mut Command) {
    let out = command.output().expect("selfplay starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
}

/// Starts the run and kills it as soon as `latest` names a checkpoint; returns the iterations
/// the state recorded at the kill.
fn start_and_kill(run: &Path, config: &Path) -> u64 {
    let mut child = selfplay()
        .args(["--game", "tictactoe", "--out"])
        .arg(run)
        .arg("--config")
        .arg(config)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("selfplay starts");
    let deadline = Instant::now() + Duration::from_secs(60);
    // `state.json` names the checkpoint once it is complete (after `latest` moves).
    let checkpointed = || {
        RunDir::open(run)
            .and_then(|r| r.read_state())
            .is_ok_and(|s| s.checkpoint.is_some())
    };
    while !checkpointed() {
        assert!(Instant::now() < deadline, "no checkpoint within 60 s");
        assert!(child.try_wait().unwrap().is_none(), "run ended early");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().expect("kill -9");
    child.wait().unwrap();
    let state = RunDir::open(run).unwrap().read_state().unwrap();
    state.iteration
}

#[test]
fn a_killed_run_resumes_and_finishes() {
    let dir = common::tempdir();
    let run = dir.path().join("run");
    let config = common::write_file(dir.path(), "tiny.toml", common::TINY_TICTACTOE);
    let done = start_and_kill(&run, &config);
    assert!(
        (1..ITERATIONS).contains(&done),
        "killed after {done} of {ITERATIONS} iterations"
    );

    let out = selfplay().arg("resume").arg(&run).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("resuming"), "{stderr}");

    let dir_run = RunDir::open(&run).unwrap();
    let records = metrics::read(&dir_run.metrics_jsonl()).unwrap();
    let iterations: Vec<u64> = records.iter().map(|r| r.iteration).collect();
    assert_eq!(iterations, (0..ITERATIONS).collect::<Vec<_>>());
    for r in &records {
        assert_eq!(r.games, 40);
        assert_eq!(r.first_wins + r.second_wins + r.draws, 40);
        assert!(
            r.samples > 0 && r.loss_total.is_some_and(f64::is_finite),
            "{r:?}"
        );
        assert!(r.score_vs_uct.is_some() && r.solver_optimal_share.is_some());
    }
    assert!(records[1..].iter().all(|r| r.score_vs_previous.is_some()));
    let csv = std::fs::read_to_string(dir_run.metrics_csv()).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), ITERATIONS as usize);
    for (i, row) in rows.iter().enumerate() {
        assert!(row.starts_with(&format!("{i},")), "{row}");
        assert_eq!(row.split(',').count(), metrics::COLUMNS.len());
    }
    for i in 0..ITERATIONS {
        let meta = checkpoint::read_meta(&dir_run.checkpoint_dir(i)).unwrap();
        assert_eq!((meta.game.as_str(), meta.iteration), ("tictactoe", i));
    }
    let state = dir_run.read_state().unwrap();
    assert_eq!(state.iteration, ITERATIONS);

    let refused = selfplay()
        .arg("resume")
        .arg(&run)
        .args(["--game", "connect4"])
        .output()
        .unwrap();
    assert!(!refused.status.success());
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(stderr.contains("--game"), "{stderr}");
    let over = selfplay()
        .args(["--game", "connect4", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert!(!over.status.success());
    assert!(String::from_utf8_lossy(&over.stderr).contains("selfplay resume"));
}

#[test]
fn an_overlapped_run_trains_on_the_previous_iterations_samples_across_a_resume() {
    let dir = common::tempdir();
    let run = dir.path().join("run");
    let text =
        common::TINY_TICTACTOE.replace("[selfplay]\n", "[selfplay]\noverlap_training = true\n");
    let config = common::write_file(dir.path(), "overlap.toml", &text);
    succeeds(
        selfplay()
            .args(["--game", "tictactoe", "--iterations", "2", "--out"])
            .arg(&run)
            .arg("--config")
            .arg(&config),
    );
    succeeds(
        selfplay()
            .arg("resume")
            .arg(&run)
            .args(["--iterations", &ITERATIONS.to_string()]),
    );

    let records = metrics::read(&RunDir::open(&run).unwrap().metrics_jsonl()).unwrap();
    assert_eq!(records.len(), ITERATIONS as usize);
    // Iteration 0 has nothing to train on yet; every later one trains on its predecessor's
    // samples, iteration 2 (the first after the resume) on those read back from chunk 1.
    assert_eq!(records[0].loss_total, None);
    assert!(records.iter().all(|r| r.train_seconds.is_some()));
    for r in &records[1..] {
        assert!(r.loss_total.is_some_and(f64::is_finite), "{r:?}");
    }
}
