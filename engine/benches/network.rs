//! Network speed: inference positions/s at several batch sizes and training samples/s, for the
//! connect-four 5x64 (2x6x7, 7 actions) and Go 9x9 6x64 (17x9x9, 82 actions) nets of the ONNX
//! Runtime reference, with achieved GFLOP/s (convolutions and linear layers; a training step
//! counts as 3 forward passes).
//!
//! Each figure is the best of several timed trials: wall-clock throughput, and throughput per
//! second of the process's CPU time (which discounts other load on a shared machine). Baselines
//! in the same run: batch norm unfolded, and the conventional NCHW `conv2d` network.
//!
//! Synthetic inputs, so no game is needed. `cargo bench -p rzero-engine --bench network`;
//! `-- --quick` for a short run, `-- --only c4` / `-- --only go` for one net, `-- --train-only`,
//! `-- --no-baseline` to skip the NCHW training baseline, `-- --no-tune` to leave the allocator
//! as it is ([`rzero_engine::network::tune_allocator`]), `-- --csv` for machine-readable
//! inference lines only (`ort_compare.py` runs them beside ONNX Runtime).

use std::time::{Duration, Instant};

use burn::module::Module;
use burn::optim::{AdamWConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::activation::{log_softmax, relu};
use burn::tensor::module::conv2d;
use burn::tensor::ops::ConvOptions;
use burn::tensor::{Bool, Device, Tensor, TensorData};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::Shape;
use rzero_engine::network::layers::ConvBn;
use rzero_engine::network::{
    Batch, InferenceNet, Isa, Net, NetConfig, NetSize, TrainConfig, Trainer,
};

/// Timing budget per measurement.
struct Budget {
    trials: usize,
    trial: Duration,
}

/// CPU time of this process (all threads), from /proc (Linux; 0 elsewhere). Throughput per
/// CPU-second discounts the time other processes on a shared machine take.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after_name = stat.rsplit(')').next().unwrap_or("");
    let ticks: Vec<f64> = after_name
        .split_whitespace()
        .skip(11)
        .take(2)
        .filter_map(|t| t.parse().ok())
        .collect();
    // utime + stime, in clock ticks of 1/100 s (CLK_TCK on Linux).
    ticks.iter().sum::<f64>() / 100.0
}

/// Best wall-clock throughput (items/s) over the trials of `run`, which processes `items`, and
/// the best throughput per second of the process's CPU time.
fn measure(budget: &Budget, items: usize, mut run: impl FnMut()) -> (f64, f64) {
    run();
    let (mut wall, mut cpu) = (0.0f64, 0.0f64);
    for _ in 0..budget.trials {
        let (start, cpu_start) = (Instant::now(), cpu_seconds());
        let mut done = 0;
        while start.elapsed() < budget.trial || done == 0 {
            run();
            done += items;
        }
        wall = wall.max(done as f64 / start.elapsed().as_secs_f64());
        let used = cpu_seconds() - cpu_start;
        if used > 0.0 {
            cpu = cpu.max(done as f64 / used);
        }
    }
    (wall, cpu)
}

fn random_inputs(n: usize, shape: Shape, rng: &mut SmallRng) -> Vec<f32> {
    (0..n * shape.len())
        .map(|_| f32::from(rng.random_bool(0.3)))
        .collect()
}

fn random_batch(n: usize, config: &NetConfig, rng: &mut SmallRng) -> Batch {
    let a = config.num_actions;
    let mask: Vec<bool> = (0..n * a)
        .map(|i| i % a == 0 || rng.random_bool(0.7))
        .collect();
    let policy = mask
        .chunks(a)
        .flat_map(|row| {
            let k = row.iter().filter(|&&m| m).count() as f32;
            row.iter().map(move |&m| if m { 1.0 / k } else { 0.0 })
        })
        .collect();
    Batch {
        inputs: random_inputs(n, config.input, rng),
        policy,
        value: (0..n).map(|_| rng.random_range(-1.0..1.0)).collect(),
        mask,
        ..Batch::default()
    }
}

fn report(what: &str, batch: usize, flops: f64, (wall, cpu): (f64, f64)) {
    println!(
        "  {what:<18} batch {batch:>3}: {wall:>7.0}/s {:>5.1} GFLOP/s | per CPU-second {cpu:>7.0}/s {:>5.1} GFLOP/s",
        wall * flops / 1e9,
        cpu * flops / 1e9
    );
}

/// The same network run the conventional way, for comparison: NCHW images through Burn's
/// `conv2d` (one matrix product per image on the CPU backend) and batch norm as its own op.
/// Heads flatten channel-major, so outputs differ from [`Net::forward`]; the work is the same.
fn nchw_forward(net: &Net, x: Tensor<4>) -> (Tensor<2>, Tensor<2>) {
    let conv_bn = |layer: &ConvBn, x: Tensor<4>| {
        let weight = layer.weight.val();
        let pad = weight.dims()[2] / 2;
        let options = ConvOptions::new([1, 1], [pad, pad], [1, 1], 1);
        layer.bn.forward(conv2d(x, weight, None, options))
    };
    let mut x = relu(conv_bn(&net.stem, x));
    for block in &net.blocks {
        let h = relu(conv_bn(&block.a, x.clone()));
        x = relu(conv_bn(&block.b, h) + x);
    }
    let p = relu(conv_bn(&net.policy_conv, x.clone())).flatten::<2>(1, 3);
    let v = relu(conv_bn(&net.value_conv, x)).flatten::<2>(1, 3);
    let v = relu(net.value_fc.forward(v));
    (net.policy_fc.forward(p), net.value_out.forward(v).tanh())
}

fn nchw_input(inputs: &[f32], n: usize, s: Shape, device: &Device) -> Tensor<4> {
    let data = TensorData::new(inputs.to_vec(), [n, s.planes, s.height, s.width]);
    Tensor::from_data(data, device)
}

/// Best throughput of `workers` threads each running `run` on its own (self-play's per-thread
/// evaluators), all items summed.
fn measure_workers(
    budget: &Budget,
    items: usize,
    workers: usize,
    run: impl Fn() + Sync,
) -> (f64, f64) {
    // Calls per worker and thread start, so the start is a small part of the time.
    const CALLS: usize = 4;
    measure(budget, items * workers * CALLS, || {
        std::thread::scope(|s| {
            for _ in 0..workers {
                s.spawn(|| (0..CALLS).for_each(|_| run()));
            }
        });
    })
}

/// Forward passes: the shipped net (CPU kernels; one thread, a batch split over two, two
/// independent workers), the same weights as a tensor program (the form other devices run, and
/// the CPU path before the kernels), batch norm unfolded, and the conventional NCHW net. With
/// `csv`, only the first two, as `INFER,rzero-...` lines for `ort_compare.py`.
fn bench_inference(
    name: &str,
    tag: &str,
    trainer: &Trainer,
    budget: &Budget,
    rng: &mut SmallRng,
    csv: bool,
) {
    let config = trainer.net().config;
    let flops = config.flops_per_position() as f64;
    let device = Device::flex();
    let kernels: InferenceNet = trainer.network();
    let tensors = InferenceNet::tensor_program(trainer.net(), &device);
    let plain: Net = trainer.net().valid();
    if !csv {
        println!("{name}: inference ({:.1} MFLOP/position)", flops / 1e6);
    }
    let line = |what: &str, batch: usize, rate: (f64, f64)| {
        if csv {
            println!("INFER,{what},{tag},{batch},{:.0}", rate.0);
        } else {
            report(what, batch, flops, rate);
        }
    };
    for batch in [1, 16, 64, 256] {
        let inputs = random_inputs(batch, config.input, rng);
        let predict = |net: &InferenceNet, threads: usize| {
            std::hint::black_box(net.predict_threads(&inputs, batch, threads));
        };
        for (what, net, threads) in [
            ("rzero-t1", &kernels, 1),
            ("rzero-t2", &kernels, 2),
            ("tensors-t1", &tensors, 1),
            ("tensors-t2", &tensors, 2),
        ] {
            line(
                what,
                batch,
                measure(budget, batch, || predict(net, threads)),
            );
        }
        let workers = measure_workers(budget, batch, 2, || predict(&kernels, 1));
        line("rzero-2workers", batch, workers);
        if csv {
            continue;
        }
        // The kernels of every other instruction set this CPU runs, against the best one above.
        for isa in Isa::available().into_iter().skip(1) {
            let net = InferenceNet::on_cpu(trainer.net(), isa);
            let rate = measure(budget, batch, || predict(&net, 1));
            report(&format!("rzero-t1, {isa:?} kernels"), batch, flops, rate);
        }
        let rate = measure(budget, batch, || {
            std::hint::black_box(plain.predict(&inputs, batch));
        });
        report("rows, separate BN", batch, flops, rate);
        let rate = measure(budget, batch, || {
            let (l, v) = nchw_forward(&plain, nchw_input(&inputs, batch, config.input, &device));
            std::hint::black_box((l.into_data(), v.into_data()));
        });
        report("NCHW conv2d, sep. BN", batch, flops, rate);
    }
}

/// One AdamW step of the NCHW network on `batch`, with the trainer's loss.
fn nchw_step(net: Net, optim: &mut ModuleOptimizer, batch: &Batch, device: &Device) -> Net {
    let (n, a, s) = (batch.len(), net.config.num_actions, net.config.input);
    let (logits, value) = nchw_forward(&net, nchw_input(&batch.inputs, n, s, device));
    let target_p = Tensor::<2>::from_data(TensorData::new(batch.policy.clone(), [n, a]), device);
    let target_v = Tensor::<1>::from_data(TensorData::new(batch.value.clone(), [n]), device);
    let illegal: Vec<bool> = batch.mask.iter().map(|&m| !m).collect();
    let illegal = Tensor::<2, Bool>::from_data(TensorData::new(illegal, [n, a]), device);
    let logp = log_softmax(logits.mask_fill(illegal, -1.0e9), 1);
    let loss =
        (value.reshape([n]) - target_v).square().mean() - (target_p * logp).sum_dim(1).mean();
    let grads = GradientsParams::from_grads(loss.backward(), &net);
    optim.step(2e-3, net, grads)
}

fn bench_training(name: &str, trainer: &mut Trainer, budget: &Budget, rng: &mut SmallRng) {
    let config = trainer.net().config;
    let flops = 3.0 * config.flops_per_position() as f64;
    let batch = random_batch(256, &config, rng);
    println!("{name}: training");
    let rate = measure(budget, batch.len(), || {
        trainer.step(&batch).expect("a finite loss");
    });
    report("rows (shipped)", batch.len(), flops, rate);
    if std::env::args().any(|a| a == "--no-baseline") {
        return;
    }
    let device = Device::flex().autodiff();
    let mut net = Some(trainer.net().clone());
    let mut optim = AdamWConfig::new().init();
    let rate = measure(budget, batch.len(), || {
        net = Some(nchw_step(
            net.take().expect("a net"),
            &mut optim,
            &batch,
            &device,
        ));
    });
    report("NCHW conv2d", batch.len(), flops, rate);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let train_only = args.iter().any(|a| a == "--train-only");
    let csv = args.iter().any(|a| a == "--csv");
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1));
    let budget = if quick {
        Budget {
            trials: 2,
            trial: Duration::from_millis(300),
        }
    } else {
        Budget {
            trials: 5,
            trial: Duration::from_secs(1),
        }
    };
    if !csv {
        println!(
            "CPU kernels: {:?} (this CPU runs {:?})",
            Isa::detect(),
            Isa::available()
        );
    }
    // The sizes of the ONNX Runtime reference (`ort_c4_reference.py`), so figures compare.
    let nets = [
        (
            "c4",
            Shape {
                planes: 2,
                height: 6,
                width: 7,
            },
            7,
            NetSize::new(5, 64),
        ),
        (
            "go",
            Shape {
                planes: 17,
                height: 9,
                width: 9,
            },
            82,
            NetSize::new(6, 64),
        ),
    ];
    if !args.iter().any(|a| a == "--no-tune") {
        rzero_engine::network::tune_allocator();
    }
    let mut rng = SmallRng::seed_from_u64(1);
    for (name, input, num_actions, size) in nets {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let config = NetConfig {
            input,
            num_actions,
            size,
        };
        let label = format!("{name} {}", config.describe_tower());
        let mut trainer = Trainer::new(config, TrainConfig::default(), 1).expect("valid config");
        // A few steps so batch-norm statistics are not the identity.
        for _ in 0..3 {
            trainer
                .step(&random_batch(64, &config, &mut rng))
                .expect("finite");
        }
        if !train_only {
            bench_inference(&label, name, &trainer, &budget, &mut rng, csv);
        }
        if !csv {
            bench_training(&label, &mut trainer, &budget, &mut rng);
        }
    }
}
