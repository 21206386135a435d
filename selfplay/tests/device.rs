//! `selfplay --device wgpu` (feature `wgpu`): a tic-tac-toe run trained on the GPU, its games'
//! positions evaluated there, reaches the preset's result: its raw policy plays an optimal move
//! in almost every reachable position, as the run measures on the GPU and as the final
//! checkpoint, loaded on the CPU, measures there.
#![cfg(feature = "wgpu")]

mod common;

use std::process::Command;

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::{DeviceChoice, InferenceNet, checkpoint};
use rzero_engine::run::{RunDir, metrics};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::Config;
use rzero_selfplay::evaluate::optimal_share;

/// The tic-tac-toe preset for 8 iterations (it plays perfectly from its 5th on the CPU),
/// evaluated every 4.
const CONFIG: &str = "[run]\niterations = 8\n[evaluation]\nevery = 4\n";

#[test]
fn a_tictactoe_run_on_the_gpu_reaches_the_presets_result() {
    let dir = common::tempdir();
    let root = dir.path().join("run");
    let file = common::write_file(dir.path(), "gpu.toml", CONFIG);
    let out = Command::new(env!("CARGO_BIN_EXE_selfplay"))
        .args(["--game", "tictactoe", "--device", "wgpu", "--out"])
        .arg(&root)
        .arg("--config")
        .arg(&file)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let run = RunDir::open(&root).unwrap();
    let config = Config::read(&run.config_path()).unwrap();
    assert_eq!(config.run.device, DeviceChoice::Wgpu);
    let records = metrics::read(&run.metrics_jsonl()).unwrap();
    assert_eq!(records.len(), 8);
    let measured = records.last().and_then(|r| r.solver_optimal_share);
    assert!(measured.is_some_and(|s| s > 0.9), "{measured:?}");
    // The final checkpoint on the CPU: the same share, give or take the devices' rounding.
    let state = run.read_state().unwrap();
    let dir = run.checkpoints_dir().join(state.checkpoint.unwrap());
    let game = TicTacToe::default();
    let meta = checkpoint::read_meta(&dir).unwrap();
    let (net, _) = checkpoint::load(&dir, &game, &meta.net, &Device::flex()).unwrap();
    let net = InferenceNet::from_net(&net, &Device::flex());
    let on_cpu = optimal_share(&game, &net, &mut SmallRng::seed_from_u64(1)).unwrap();
    let (cpu, gpu) = (on_cpu.unwrap(), measured.unwrap());
    assert!(
        (cpu - gpu).abs() < 0.002,
        "{cpu} on the CPU, {gpu} on the GPU"
    );
}
