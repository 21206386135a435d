//! `--device` on `arena` and `play`: a name that is no device, and a backend this build left
//! out, fail with one line; with the `wgpu` feature the shipped tic-tac-toe model plays on the
//! GPU as on the CPU (it draws every game against the perfect player), and a device the
//! machine lacks is named in one line.

use crate::support;

use std::process::Output;

#[cfg(feature = "wgpu")]
use rzero_arena::formats::records::Outcome;
use rzero_engine::network::DeviceChoice;
use support::{arena, play, stderr};

/// The shipped tic-tac-toe model at 400 simulations a move.
const MODEL: &str = concat!(
    "az:",
    env!("CARGO_MANIFEST_DIR"),
    "/models/tictactoe:sims=400"
);

/// Asserts that `out` failed with `code` and the single line `PROGRAM: message`.
fn fails(out: &Output, code: i32, program: &str, message: &str) {
    let text = stderr(out);
    assert_eq!(out.status.code(), Some(code), "{text}");
    assert_eq!(text, format!("{program}: {message}\n"));
}

/// A tic-tac-toe match of the shipped model against the solver on `device`, written to `out`.
fn model_against_solver(device: &str, out: &std::path::Path) -> Output {
    let out = out.to_str().unwrap();
    let args = [
        "--game",
        "tictactoe",
        "--players",
        MODEL,
        "solver",
        "--games",
        "4",
    ];
    arena(&[&args[..], &["--out", out, "--device", device]].concat())
}

#[test]
fn unknown_devices_and_missing_backends_fail_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("games.jsonl");
    let unknown = "invalid value 'tpu' for '--device <DEVICE>': unknown device 'tpu': expected \
                   cpu, wgpu, vulkan, cuda[:N] or rocm[:N]";
    fails(&model_against_solver("tpu", &out), 2, "arena", unknown);
    fails(&play(&["--device", "tpu"], ""), 2, "play", unknown);
    let missing = [
        DeviceChoice::Wgpu,
        DeviceChoice::Cuda(2),
        DeviceChoice::Rocm(0),
    ]
    .into_iter()
    .find(|d| !d.is_built());
    if let Some(device) = missing {
        let feature = device.feature().unwrap();
        let why =
            format!("device {device} is not in this build: rebuild with `--features {feature}`");
        let name = device.to_string();
        fails(&model_against_solver(&name, &out), 1, "arena", &why);
        let curve = arena(&["curve", "no-such-run", "--device", &name]);
        fails(&curve, 1, "arena", &why);
        fails(&play(&["--device", &name], ""), 1, "play", &why);
    }
    assert!(!out.exists(), "no results file without a device");
}

#[cfg(feature = "wgpu")]
#[test]
fn the_shipped_model_plays_perfectly_on_the_gpu() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("games.jsonl");
    let result = model_against_solver("wgpu", &out);
    assert!(result.status.success(), "{}", stderr(&result));
    let records = rzero_arena::matches::read_records(&out).unwrap();
    assert_eq!(records.len(), 4);
    for record in &records {
        assert_eq!(record.outcome, Outcome::Draw, "{record:?}");
    }
    // `play` on the GPU: the model's first move, through a pipe.
    let played = play(
        &[
            "--game",
            "tictactoe",
            "--device",
            "wgpu",
            "--color",
            "second",
        ],
        "quit\n",
    );
    let text = support::stdout(&played);
    assert!(played.status.success(), "{}", stderr(&played));
    assert!(text.contains("rzero (X) plays "), "{text}");
}

#[cfg(feature = "wgpu")]
#[test]
fn a_machine_without_vulkan_is_told_so_in_one_line() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_play"))
        .args(["--game", "tictactoe", "--device", "vulkan"])
        .env("VK_ICD_FILENAMES", "/nonexistent.json")
        .env("VK_DRIVER_FILES", "/nonexistent.json")
        .output()
        .unwrap();
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(
        text.starts_with("play: no vulkan device: ") && text.lines().count() == 1,
        "{text}"
    );
}
