//! The `selfplay` binary: every failure is one `selfplay: ...` line and a non-zero exit, bad
//! `--device` values included.

use crate::common;

use std::path::Path;
use std::process::Command;

use rzero_engine::network::DeviceChoice;

/// Runs `selfplay args`; returns the exit code and stderr.
fn selfplay(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_selfplay"))
        .args(args)
        .output()
        .expect("selfplay runs");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

/// Asserts a failure whose only message is one line containing `needle`.
fn fails_with(args: &[&str], needle: &str) -> i32 {
    let (code, stderr) = selfplay(args);
    assert_ne!(code, 0, "{args:?} should fail");
    let last = stderr.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("selfplay: ") && last.contains(needle),
        "{args:?}: {stderr}"
    );
    code
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn bad_flags_are_one_line_and_exit_2() {
    assert_eq!(fails_with(&["--bogus"], "--bogus"), 2);
    assert_eq!(fails_with(&["--game", "chess", "--out", "x"], "chess"), 2);
    assert_eq!(fails_with(&[], "--out RUN_DIR"), 2);
    assert_eq!(fails_with(&["start"], "--out RUN_DIR"), 2);
    let both = [
        "--game",
        "go",
        "--out",
        "x",
        "--iterations",
        "2",
        "--hours",
        "1",
    ];
    assert_eq!(fails_with(&both, "cannot be used with"), 2);
    for args in [&["--bogus"][..], &[]] {
        assert_eq!(selfplay(args).1.lines().count(), 1, "{args:?}");
    }
}

#[test]
fn a_run_is_created_once_then_resumed() {
    let dir = common::tempdir();
    let run = dir.path().join("run");
    let file = common::write_file(dir.path(), "tiny.toml", common::TINY_TICTACTOE);
    let start = [
        "--game",
        "tictactoe",
        "--out",
        path(&run),
        "--config",
        path(&file),
        "--iterations",
        "1",
    ];
    let (code, stderr) = selfplay(&start);
    assert_eq!(code, 0, "{stderr}");
    assert!(run.join("config.toml").is_file() && run.join("state.json").is_file());
    fails_with(&start, "selfplay resume");
    // `start` named is the same command as the shorthand.
    fails_with(&[&["start"][..], &start].concat(), "selfplay resume");
    // What a run is cannot be given on resuming.
    fails_with(&["resume", path(&run), "--game", "go"], "--game");
    let (code, stderr) = selfplay(&["resume", path(&run)]);
    assert!(code == 0 && stderr.contains("nothing to do"), "{stderr}");
    fails_with(&["resume", path(dir.path())], "not a run directory");
    fails_with(&["plot", path(dir.path())], "not a run directory");
    let empty = dir.path().join("empty");
    let config = rzero_selfplay::Config::preset(rzero_selfplay::GameKind::TicTacToe, None).unwrap();
    rzero_selfplay::rundir::create(&empty, &config).unwrap();
    fails_with(&["plot", path(&empty)], "no metrics recorded yet");
}

#[test]
fn bad_configs_name_the_file_and_key() {
    let dir = common::tempdir();
    let file = common::write_file(dir.path(), "my.toml", "[training]\nbatch_sise = 3\n");
    let out = dir.path().join("run");
    let args = ["--game", "go", "--out", path(&out), "--config", path(&file)];
    fails_with(&args, "my.toml: training: unknown field `batch_sise`");
    assert!(!out.exists(), "nothing is created for a bad config");
    fails_with(
        &["--game", "go", "--size", "40", "--out", path(&out)],
        "--size 40",
    );
    fails_with(
        &["--game", "connect4", "--komi", "1", "--out", path(&out)],
        "--komi",
    );
    let notes = common::write_file(dir.path(), "notes.txt", "");
    let busy = notes.parent().unwrap();
    fails_with(&["--game", "go", "--out", path(busy)], "not empty");
}

#[test]
fn td0_trains_a_table_measures_it_and_continues_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("td");
    let args = ["td0", "--out", path(&out), "--games", "4000"];
    let (code, stderr) = selfplay(&[&args[..], &["--eval-every", "2000"]].concat());
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("selfplay: td0: 4000 games"), "{stderr}");
    let csv = std::fs::read_to_string(out.join("td0.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert_eq!((rows[0][0], rows[1][0]), (2000.0, 4000.0));
    assert!(
        rows.iter()
            .all(|r| r[2] > 0.5 && r[2] <= 1.0 && r[4] == 100.0),
        "{csv}"
    );
    // The same --out continues the table up to the new total.
    let more = ["td0", "--out", path(&out), "--games", "5000"];
    let (code, stderr) = selfplay(&more);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("td0: 5000 games"), "{stderr}");
    let (_, stderr) = selfplay(&more);
    assert!(stderr.contains("nothing to do"), "{stderr}");
}

#[test]
fn td0_flags_are_checked() {
    fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        [&["td0", "--out", "x"][..], extra].concat()
    }
    // The training flags are not td0's: clap refuses them.
    fails_with(&with(&["--game", "connect4"]), "--game");
    fails_with(&with(&["--alpha", "0"]), "--alpha 0 is not in (0, 1]");
    fails_with(&with(&["--epsilon", "1.5"]), "--epsilon 1.5");
    fails_with(&with(&["--iterations", "3"]), "--iterations");
    fails_with(&with(&["--eval-every", "0"]), "--eval-every");
    fails_with(&["td0"], "--out");
    fails_with(&["sarsa", "--out", "x"], "sarsa");
}

/// The first GPU backend this build left out, if any.
fn missing_backend() -> Option<DeviceChoice> {
    [
        DeviceChoice::Wgpu,
        DeviceChoice::Cuda(1),
        DeviceChoice::Rocm(0),
    ]
    .into_iter()
    .find(|d| !d.is_built())
}

#[test]
fn bad_devices_fail_in_one_line_before_anything_is_written() {
    let dir = common::tempdir();
    let run = dir.path().join("run");
    let start = |device| {
        [
            "--game",
            "tictactoe",
            "--out",
            path(&run),
            "--device",
            device,
        ]
    };
    let unknown = "unknown device 'tpu': expected cpu, wgpu, vulkan, cuda[:N] or rocm[:N]";
    assert_eq!(fails_with(&start("tpu"), unknown), 2);
    let file = common::write_file(dir.path(), "gpu.toml", "[run]\ndevice = \"tpu\"\n");
    let args = ["--game", "go", "--out", path(&run), "--config", path(&file)];
    fails_with(&args, unknown);
    assert!(selfplay(&args).1.contains("gpu.toml"));
    assert!(!run.exists());
    if let Some(device) = missing_backend() {
        let feature = device.feature().unwrap();
        let why =
            format!("device {device} is not in this build: rebuild with `--features {feature}`");
        let name = device.to_string();
        assert_eq!(fails_with(&start(&name), &why), 1);
        assert!(
            !run.exists(),
            "no run directory for a device that cannot open"
        );
        // Resuming on it leaves the run's config as it was.
        let file = common::write_file(dir.path(), "tiny.toml", common::TINY_TICTACTOE);
        let tiny = [
            "--game",
            "tictactoe",
            "--out",
            path(&run),
            "--config",
            path(&file),
        ];
        let (code, stderr) = selfplay(&[&tiny[..], &["--iterations", "1"]].concat());
        assert_eq!(code, 0, "{stderr}");
        let before = std::fs::read(run.join("config.toml")).unwrap();
        fails_with(&["resume", path(&run), "--device", &name], &why);
        assert_eq!(std::fs::read(run.join("config.toml")).unwrap(), before);
    }
}
