//! The network on a GPU backend against the CPU (feature `wgpu`): forward passes on the shipped
//! models and on nets of every game, training steps, and checkpoints written on one device and
//! read on the other. Where the machine has no GPU, Mesa's lavapipe (a Vulkan 1.3 device on the
//! CPU, Debian's `mesa-vulkan-drivers`) is the device; without any, every test here fails,
//! naming what to install.

use rzero_engine::Game;
use rzero_engine::network::burn::module::Module;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::{self, META_FILE, WEIGHTS_FILE};
use rzero_engine::network::{
    Batch, DeviceChoice, InferenceNet, Losses, NetConfig, OptimizerKind, TrainConfig, Trainer,
};
use rzero_games::connect4::Connect4;
use rzero_games::go::Go;
use rzero_games::tictactoe::TicTacToe;

use super::common::{Scratch, batch_of, encode_all, random_positions};
use super::shipped::{check_shipped_models, worst};

/// Differences allowed between the devices' training losses and outputs after training, which
/// sum in other orders.
const TRAINED: f32 = 1e-3;

/// Positions a forward pass on the device is compared on: fewer than the CPU tests' 300, since
/// lavapipe (the device where there is no GPU) runs the kernels about 25 times slower than the
/// CPU path. A batch of 64 still runs every kernel; the Go case below keeps 600 for its chunks.
const ON_DEVICE: usize = 64;

/// The wgpu device.
fn gpu() -> Device {
    DeviceChoice::Wgpu.open().unwrap_or_else(|e| panic!("{e}"))
}

/// `game`'s default architecture, a batch of `batch` of its positions, and `n` positions' inputs.
fn setup<G: Game>(game: &G, batch: usize, n: usize) -> (NetConfig, Batch, Vec<f32>) {
    let config = NetConfig::default_for(game);
    let positions = random_positions(game, batch, 1);
    let values: Vec<f32> = (0..batch).map(|i| ((i % 3) as f32 - 1.0) * 0.5).collect();
    let batch = batch_of(&positions, &values, &config);
    let inputs = encode_all(&random_positions(game, n, 2), game.shape().len());
    (config, batch, inputs)
}

/// Trains `trainer` `steps` steps on `batch`, returning the losses.
fn train(trainer: &mut Trainer, batch: &Batch, steps: usize) -> Vec<Losses> {
    (0..steps).map(|_| trainer.step(batch).unwrap()).collect()
}

/// The inference net on `device` and the plain net moved to `device` give the CPU's plain
/// outputs on `n` positions, for a net trained 3 steps on the CPU (so batch norm's running
/// statistics are not the identity).
fn forward_matches<G: Game>(game: G, n: usize) {
    let (config, batch, inputs) = setup(&game, 64, n);
    let mut trainer = Trainer::new(config, TrainConfig::default(), 7).unwrap();
    train(&mut trainer, &batch, 3);
    let net = trainer.net().valid();
    let (want_p, want_v) = net.predict(&inputs, n);
    let device = gpu();
    let moved = net.to_device(&device);
    let fused = InferenceNet::from_net(&moved, &device);
    for (what, (p, v)) in [
        ("inference net", fused.predict_threads(&inputs, n, 2)),
        ("plain net", moved.predict(&inputs, n)),
    ] {
        let (dp, dv) = (worst(&p, &want_p), worst(&v, &want_v));
        assert!(
            dp < 1e-4 && dv < 1e-4,
            "{} {what}: logits off by {dp}, values by {dv}",
            G::NAME
        );
    }
}

#[test]
fn the_shipped_models_play_on_the_gpu_as_on_the_cpu() {
    check_shipped_models(&gpu(), ON_DEVICE);
}

#[test]
fn nets_of_every_game_run_on_the_gpu_as_on_the_cpu() {
    forward_matches(TicTacToe::default(), ON_DEVICE);
    forward_matches(Connect4::default(), ON_DEVICE);
    // 600 9x9 positions are more than one product on a device takes (479 at 48 channels): the
    // batch goes through in two chunks.
    forward_matches(Go::default(), 600);
}

/// Five steps from the same seed on both devices, on a batch of 16 (lavapipe trains Go's
/// default net at seconds a step): the same losses, then the same outputs. With
/// SGD at a small learning rate, since training amplifies the devices' rounding: AdamW's first
/// steps move every weight by about the learning rate in the sign of its gradient, so a gradient
/// that is zero but for rounding moves either way (Go's value loss 2.7% apart at the fifth
/// step); SGD at 0.02 left Go's outputs 4% apart after five steps, at 0.002 1.4e-4 (on a batch
/// of 64).
fn training_matches<G: Game>(game: G) {
    let (config, batch, inputs) = setup(&game, 16, 100);
    let tc = TrainConfig {
        optimizer: OptimizerKind::Sgd {
            momentum: 0.9,
            nesterov: false,
        },
        learning_rate: 0.002,
        ..TrainConfig::default()
    };
    let mut cpu = Trainer::new(config, tc, 3).unwrap();
    let mut gpu = Trainer::on_device(config, tc, 3, gpu()).unwrap();
    let (want, got) = (train(&mut cpu, &batch, 5), train(&mut gpu, &batch, 5));
    for (step, (w, g)) in want.iter().zip(&got).enumerate() {
        let off = worst(&[g.total, g.value, g.policy], &[w.total, w.value, w.policy]);
        assert!(off < TRAINED, "{} step {step}: {g:?} vs {w:?}", G::NAME);
    }
    let (want_p, want_v) = cpu.network().predict(&inputs, 100);
    let (p, v) = gpu.network().predict(&inputs, 100);
    let (dp, dv) = (worst(&p, &want_p), worst(&v, &want_v));
    assert!(
        dp < TRAINED && dv < TRAINED,
        "{} after training: logits off by {dp}, values by {dv}",
        G::NAME
    );
}

#[test]
fn training_on_the_gpu_follows_the_cpu() {
    training_matches(TicTacToe::default());
    training_matches(Connect4::default());
    training_matches(Go::default());
}

/// The weights file of the checkpoint at `dir`.
fn weights(dir: &std::path::Path) -> Vec<u8> {
    std::fs::read(dir.join(WEIGHTS_FILE)).unwrap()
}

/// Loads the checkpoint `from` onto `device` and saves it again as `to`.
fn through(device: &Device, from: &std::path::Path, to: &std::path::Path) {
    let game = TicTacToe::default();
    let meta = checkpoint::read_meta(from).unwrap();
    let (net, meta) = checkpoint::load(from, &game, &meta.net, device).unwrap();
    checkpoint::save(to, &net, &meta, None).unwrap();
}

#[test]
fn checkpoints_move_between_the_devices_bit_for_bit() {
    let game = TicTacToe::default();
    let (config, batch, inputs) = setup(&game, 64, 50);
    let scratch = Scratch::new("device-checkpoints");
    let path = |name: &str| scratch.join(name);
    let tc = TrainConfig::default();
    let on_cpu = Trainer::new(config, tc, 5).unwrap();
    let mut on_gpu = Trainer::on_device(config, tc, 5, gpu()).unwrap();
    // The same seed on either device: the same files, metadata included (no device in them).
    on_cpu
        .save_checkpoint(&path("cpu"), &game, 0, "h".into())
        .unwrap();
    on_gpu
        .save_checkpoint(&path("gpu"), &game, 0, "h".into())
        .unwrap();
    for file in [WEIGHTS_FILE, META_FILE] {
        let read = |dir: &str| std::fs::read(path(dir).join(file)).unwrap();
        assert_eq!(read("cpu"), read("gpu"), "{file}");
    }
    // Trained on the GPU, read on the CPU and written again: the same weights, the same outputs.
    train(&mut on_gpu, &batch, 3);
    on_gpu
        .save_checkpoint(&path("trained"), &game, 1, "h".into())
        .unwrap();
    through(&Device::flex(), &path("trained"), &path("via-cpu"));
    through(&gpu(), &path("via-cpu"), &path("via-gpu"));
    assert_eq!(weights(&path("trained")), weights(&path("via-cpu")));
    assert_eq!(weights(&path("trained")), weights(&path("via-gpu")));
    let (net, _) = checkpoint::load(&path("trained"), &game, &config, &Device::flex()).unwrap();
    let (p, v) = InferenceNet::from_net(&net, &Device::flex()).predict(&inputs, 50);
    let (want_p, want_v) = on_gpu.network().predict(&inputs, 50);
    assert!(worst(&p, &want_p) < 1e-4 && worst(&v, &want_v) < 1e-4);
    // Resumed with its optimizer state on either device, training goes on alike.
    let resumed = |device: &Device| {
        let (mut t, _) = checkpoint::resume(&path("trained"), &game, &config, tc, device).unwrap();
        train(&mut t, &batch, 2)
    };
    let (cpu_next, gpu_next) = (resumed(&Device::flex()), resumed(&gpu()));
    let want = train(&mut on_gpu, &batch, 2);
    for (c, (g, w)) in cpu_next.iter().zip(gpu_next.iter().zip(&want)) {
        assert_eq!(g, w, "a GPU resume continues exactly");
        assert!(worst(&[c.total], &[w.total]) < TRAINED, "{c:?} vs {w:?}");
    }
}
