//! Throughput of a scaled-out run against the single-process one, on tic-tac-toe (the preset,
//! `ITERATIONS` iterations, the run in a folder store): games per second of one `selfplay`
//! process, and of a learner with 1 and 2 actor processes (one thread each); then the
//! learner's cost per new sample (taking chunks in from the store, and training), and from
//! those how many actors one learner can feed.
//!
//! `cargo bench -p rzero-selfplay --bench scaleout`

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Instant;

use rzero_engine::run::metrics::{self, IterationMetrics};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::replay::{ChunkSpec, Sample, encode_chunk};
use rzero_selfplay::scaleout::chunk_name;
use rzero_selfplay::store::Store;

#[path = "../tests/common/mod.rs"]
mod common;

const ITERATIONS: u64 = 10;

fn selfplay() -> Command {
    Command::new(env!("CARGO_BIN_EXE_selfplay"))
}

fn config(dir: &Path) -> String {
    let path = dir.join("bench.toml");
    let toml = format!(
        "[game]\nname = \"tictactoe\"\n[run]\niterations = {ITERATIONS}\n\
         [evaluation]\nevery = 1000\n"
    );
    std::fs::write(&path, toml).unwrap();
    path.to_str().unwrap().to_owned()
}

fn quiet(mut command: Command) -> Child {
    command
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// Games and wall seconds of the run whose metrics are in `run`, and its records.
fn measured(run: &Path, seconds: f64) -> (u64, f64, Vec<IterationMetrics>) {
    let records = metrics::read(&run.join("metrics.jsonl")).unwrap();
    (records.iter().map(|r| r.games).sum(), seconds, records)
}

fn single_process(dir: &Path) -> (u64, f64, Vec<IterationMetrics>) {
    let run = dir.join("single");
    let started = Instant::now();
    let mut command = selfplay();
    command.args(["--out", run.to_str().unwrap(), "--config", &config(dir)]);
    assert!(quiet(command).wait().unwrap().success());
    measured(&run, started.elapsed().as_secs_f64())
}

fn scaled_out(dir: &Path, actors: usize) -> (u64, f64, Vec<IterationMetrics>) {
    let run = dir.join(format!("actors-{actors}"));
    let url = run.to_str().unwrap();
    let started = Instant::now();
    let mut learner = selfplay();
    let work = dir.join(format!("work-{actors}"));
    learner.args(["learner", "--run", url, "--config", &config(dir)]);
    learner.args(["--work", work.to_str().unwrap()]);
    let mut learner = quiet(learner);
    let children: Vec<Child> = (0..actors)
        .map(|i| {
            let mut actor = selfplay();
            let id = format!("bench{i}");
            actor.args(["actor", "--run", url, "--id", &id, "--threads", "1"]);
            let log = std::fs::File::create(dir.join(format!("actor-{actors}-{i}.log"))).unwrap();
            actor.stdout(Stdio::null()).stderr(log).spawn().unwrap()
        })
        .collect();
    assert!(learner.wait().unwrap().success());
    let seconds = started.elapsed().as_secs_f64();
    for mut child in children {
        assert!(child.wait().unwrap().success());
    }
    measured(&run, seconds)
}

/// Samples per second of playing (waits left out) in an actor's log lines
/// (`...: 32 games, 240 samples, network 3 (0.212s)`).
fn actor_samples_per_second(log: &Path) -> f64 {
    let (mut samples, mut seconds) = (0.0, 0.0);
    for line in std::fs::read_to_string(log).unwrap().lines() {
        let Some((_, rest)) = line.split_once(" games, ") else {
            continue;
        };
        let count: f64 = rest.split(' ').next().unwrap().parse().unwrap();
        let time = rest.rsplit('(').next().unwrap().trim_end_matches("s)");
        samples += count;
        seconds += time.parse::<f64>().unwrap();
    }
    samples / seconds
}

/// Seconds per sample to list, fetch and decode actor chunks from a folder store.
fn ingest_seconds_per_sample(dir: &Path, samples: &[Sample]) -> f64 {
    let store = Store::open(dir.join("ingest").to_str().unwrap()).unwrap();
    let spec = ChunkSpec::of(&TicTacToe::default());
    let bytes = encode_chunk(&spec, 0, samples).unwrap();
    let chunks = 200;
    for seq in 0..chunks {
        store
            .put(
                &format!("replay/actors/{}", chunk_name("b", 1, seq)),
                bytes.clone(),
            )
            .unwrap();
    }
    let started = Instant::now();
    let mut taken = 0;
    for name in store.list("replay/actors").unwrap() {
        let bytes = store
            .get(&format!("replay/actors/{name}"))
            .unwrap()
            .unwrap();
        let chunk = rzero_selfplay::replay::decode_chunk(&bytes, &spec, Path::new(&name)).unwrap();
        taken += chunk.samples.len();
    }
    started.elapsed().as_secs_f64() / taken as f64
}

fn main() {
    let dir = tempfile::tempdir().unwrap();
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_owned())
        })
        .unwrap_or_default();
    println!(
        "tic-tac-toe preset, {ITERATIONS} iterations, no evaluation; {cpu}, {} cores",
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    println!("| setup | games | wall s | games/s | vs single |");
    println!("|---|---|---|---|---|");
    let (games, secs, _) = single_process(dir.path());
    let base = games as f64 / secs;
    println!("| single process (2 threads) | {games} | {secs:.1} | {base:.1} | 1.00 |");
    let mut runs = Vec::new();
    for actors in [1, 2] {
        let (games, secs, records) = scaled_out(dir.path(), actors);
        let rate = games as f64 / secs;
        let setup = format!("learner + {actors} actor process(es), 1 thread each");
        println!(
            "| {setup} | {games} | {secs:.1} | {rate:.1} | {:.2} |",
            rate / base
        );
        runs.push((secs, records));
    }
    let per_actor = actor_samples_per_second(&dir.path().join("actor-1-0.log"));
    let (_, two) = &runs[1];
    let samples: u64 = two.iter().map(|r| r.samples).sum();
    let train: f64 = two.iter().filter_map(|r| r.train_seconds).sum();
    let train_per_sample = train / samples as f64;
    let chunk = common::random_samples(&TicTacToe::default(), 25, 1);
    let ingest = ingest_seconds_per_sample(dir.path(), &chunk);
    let learner_rate = 1.0 / (ingest + train_per_sample);
    println!();
    println!(
        "learner, per new sample: ingest {:.1} us (list, get, decode from a folder store), \
         training {:.1} us (train_ratio 4, batch 64)",
        ingest * 1e6,
        train_per_sample * 1e6
    );
    println!(
        "learner capacity {learner_rate:.0} samples/s; one actor thread plays {per_actor:.0} \
         samples/s -> one learner feeds about {:.1} actor threads",
        learner_rate / per_actor
    );
}
