//! `selfplay --device wgpu` (feature `wgpu`): a short tic-tac-toe run trained on the GPU, its
//! games' positions evaluated there, learns as it does on the CPU, and its final checkpoint,
//! loaded on the CPU, measures there what the run measured on the GPU. That the preset goes on
//! to perfect play is shown on the CPU (`scaleout.rs`); that a training step on the GPU is the
//! CPU's, by `tests/network`. The run is short because lavapipe, the CPU's Vulkan device,
//! trains slowly (docs/performance.md, "Figures behind the defaults").
#![cfg(feature = "wgpu")]

use crate::common;

use std::process::Command;

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::{DeviceChoice, InferenceNet, checkpoint};
use rzero_engine::run::{RunDir, metrics};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::Config;
use rzero_selfplay::evaluate::optimal_share;

/// The tic-tac-toe preset for 2 iterations of 100 games, its raw policy measured after each
/// (and the fewest evaluation games). On the CPU, with seeds 1 to 5, its optimal share was 0.72
/// to 0.75 after the first and 0.79 to 0.82 after the second.
const CONFIG: &str = "[run]\niterations = 2\n[selfplay]\ngames_per_iteration = 100\n\
                      [evaluation]\nevery = 1\ngames = 2\n";

#[test]
fn a_tictactoe_run_on_the_gpu_learns_and_its_checkpoint_reads_on_the_cpu() {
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
    let shares: Vec<f64> = records
        .iter()
        .filter_map(|r| r.solver_optimal_share)
        .collect();
    assert_eq!(shares.len(), 2, "{records:?}");
    assert!(
        shares[0] > 0.65 && shares[1] > shares[0] + 0.03,
        "{shares:?}"
    );
    let measured = shares.last().copied();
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
