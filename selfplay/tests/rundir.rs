//! Run directory rules: create, refuse, resume, the `latest` pointer and stale temp files.

use crate::common;

use std::fs;

use rzero_selfplay::rundir;
use rzero_selfplay::{Config, GameKind, Overrides};

fn ttt() -> Config {
    Config::preset(GameKind::TicTacToe, None).unwrap()
}

#[test]
fn creates_into_a_missing_or_empty_directory() {
    let dir = common::tempdir();
    let fresh = dir.path().join("a/b");
    let run = rundir::create(&fresh, &ttt()).unwrap();
    assert!(run.config_path().is_file() && run.state_path().is_file());
    assert!(run.checkpoints_dir().is_dir() && run.replay_dir().is_dir());
    assert_eq!(rundir::read_config(&run).unwrap(), ttt());
    assert_eq!(run.read_state().unwrap(), rundir::initial_state(&ttt()));
    let empty = dir.path().join("empty");
    fs::create_dir(&empty).unwrap();
    rundir::create(&empty, &ttt()).unwrap();
}

#[test]
fn refuses_a_non_empty_directory_and_a_second_creation() {
    let dir = common::tempdir();
    common::write_file(dir.path(), "notes.txt", "mine");
    let err = rundir::create(dir.path(), &ttt()).unwrap_err().to_string();
    assert!(err.contains("not empty"), "{err}");
    assert!(
        fs::read_dir(dir.path()).unwrap().count() == 1,
        "nothing was written"
    );
    let run_dir = dir.path().join("run");
    rundir::create(&run_dir, &ttt()).unwrap();
    let err = rundir::create(&run_dir, &ttt()).unwrap_err().to_string();
    assert!(err.contains("selfplay resume"), "{err}");
}

#[test]
fn resume_refuses_what_is_not_a_run() {
    let dir = common::tempdir();
    let err = rundir::resume(dir.path(), &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("not a run directory"), "{err}");
    let missing = dir.path().join("missing");
    assert!(rundir::resume(&missing, &Overrides::default()).is_err());
}

#[test]
fn resume_refuses_another_game_size_or_seed() {
    let dir = common::tempdir();
    let go = Config::preset(GameKind::Go, Some(7)).unwrap();
    rundir::create(dir.path(), &go).unwrap();
    let refused = [
        Overrides {
            game: Some(GameKind::Connect4),
            ..Overrides::default()
        },
        Overrides {
            size: Some(9),
            ..Overrides::default()
        },
        Overrides {
            seed: Some(go.run.seed + 1),
            ..Overrides::default()
        },
    ];
    for flags in refused {
        let err = rundir::resume(dir.path(), &flags).unwrap_err().to_string();
        assert!(
            err.contains("cannot change on resuming") && !err.contains('\n'),
            "{err}"
        );
    }
    let same = Overrides {
        game: Some(GameKind::Go),
        size: Some(7),
        ..Overrides::default()
    };
    rundir::resume(dir.path(), &same).unwrap();
}

#[test]
fn resume_applies_budget_flags_and_rewrites_the_config() {
    let dir = common::tempdir();
    rundir::create(dir.path(), &ttt()).unwrap();
    let flags = Overrides {
        iterations: Some(77),
        threads: Some(1),
        ..Overrides::default()
    };
    let resumed = rundir::resume(dir.path(), &flags).unwrap();
    assert_eq!(resumed.config.run.iterations, 77);
    let on_disk = rundir::read_config(&resumed.run).unwrap();
    assert_eq!((on_disk.run.iterations, on_disk.selfplay.threads), (77, 1));
    assert_eq!(on_disk.hash(), ttt().hash(), "budget flags keep the hash");
}

#[test]
fn resume_cleans_stale_temporary_files_only() {
    let dir = common::tempdir();
    let run = rundir::create(dir.path(), &ttt()).unwrap();
    let checkpoint = run.checkpoint_dir(3);
    fs::create_dir_all(&checkpoint).unwrap();
    let stale = [
        run.root().join(".state.json.4242.tmp"),
        run.replay_dir().join(".chunk-000003.bin.17.tmp"),
        run.plots_dir().join(".losses.png.9.tmp.png"),
        checkpoint.join(".model.bin.5.tmp"),
    ];
    let kept = [
        run.replay_dir().join("chunk-000002.bin"),
        checkpoint.join("model.bin"),
    ];
    for path in stale.iter().chain(&kept) {
        fs::write(path, b"x").unwrap();
    }
    let resumed = rundir::resume(dir.path(), &Overrides::default()).unwrap();
    let mut cleaned = resumed.cleaned.clone();
    cleaned.sort();
    let mut expected = stale.to_vec();
    expected.sort();
    assert_eq!(cleaned, expected);
    assert!(stale.iter().all(|p| !p.exists()) && kept.iter().all(|p| p.exists()));
}

#[test]
fn latest_names_the_newest_complete_checkpoint() {
    let dir = common::tempdir();
    let run = rundir::create(dir.path(), &ttt()).unwrap();
    assert_eq!(run.latest_checkpoint().unwrap(), None);
    assert!(run.checkpoint_dir(12).ends_with("checkpoints/iter-000012"));
    assert!(run.chunk_path(12).ends_with("replay/chunk-000012.bin"));
    fs::create_dir_all(run.checkpoint_dir(12)).unwrap();
    run.set_latest(12).unwrap();
    assert_eq!(
        fs::read_to_string(run.latest_path()).unwrap(),
        "iter-000012\n"
    );
    assert_eq!(
        run.latest_checkpoint().unwrap(),
        Some(run.checkpoint_dir(12))
    );
    run.set_latest(13).unwrap(); // a directory that does not exist
    let err = run.latest_checkpoint().unwrap_err().to_string();
    assert!(err.contains("iter-000013"), "{err}");
}

#[test]
fn a_damaged_state_or_config_is_reported() {
    let dir = common::tempdir();
    let run = rundir::create(dir.path(), &ttt()).unwrap();
    fs::write(run.state_path(), "{ \"format\": 1, ").unwrap();
    let err = rundir::resume(dir.path(), &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("state.json"), "{err}");
    run.write_state(&rundir::initial_state(&ttt())).unwrap();
    fs::write(run.config_path(), "[search]\nsimulations = 0\n").unwrap();
    let err = rundir::resume(dir.path(), &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("config.toml"), "{err}");
}

#[test]
fn the_state_names_the_checkpoint_a_resume_reloads() {
    let dir = common::tempdir();
    let run = rundir::create(dir.path(), &ttt()).unwrap();
    let mut state = run.read_state().unwrap();
    assert_eq!(run.state_checkpoint(&state).unwrap(), None);
    fs::create_dir_all(run.checkpoint_dir(4)).unwrap();
    state.checkpoint = Some("iter-000004".into());
    assert_eq!(
        run.state_checkpoint(&state).unwrap(),
        Some(run.checkpoint_dir(4))
    );
    // `latest` may already be ahead (a run killed between the two writes): the state wins.
    fs::create_dir_all(run.checkpoint_dir(6)).unwrap();
    run.set_latest(6).unwrap();
    assert_eq!(
        run.state_checkpoint(&state).unwrap(),
        Some(run.checkpoint_dir(4))
    );
    state.checkpoint = Some("iter-000005".into());
    let err = run.state_checkpoint(&state).unwrap_err().to_string();
    assert!(
        err.contains("state.json") && err.contains("iter-000005"),
        "{err}"
    );
}
