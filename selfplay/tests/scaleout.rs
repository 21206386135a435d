//! Scaled-out runs with real parts: `selfplay learner` and `selfplay actor` as separate
//! processes over real object-store servers started by the tests on the loopback interface
//! ([`servers`]: `s3s-fs` for S3, Azurite for Azure) or over a folder, on tic-tac-toe.
//!
//! The servers must be installed (`.ci/run` does); the tests fail, saying how, without them.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::servers::Server;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::bot::MinimaxBot;
use rzero_engine::contest::{BotSeat, mean_score, play_pairs};
use rzero_engine::network::{InferenceNet, checkpoint};
use rzero_engine::run::RunState;
use rzero_engine::run::metrics::{self, IterationMetrics};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::evaluate::net_bot;
use rzero_selfplay::play_games::PlaySettings;
use rzero_selfplay::replay::{ChunkSpec, encode_chunk};
use rzero_selfplay::scaleout::chunk_actor;
use rzero_selfplay::store::Store;
use rzero_selfplay::{Config, GameKind};
use tempfile::TempDir;

use crate::common;

/// The processes of one test at a time: the machine has two cores.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// A run's URL, the variables its roles need, and where its objects lie on disk.
struct Run {
    url: String,
    env: Vec<(String, String)>,
    /// Where its objects lie on disk (`None` on Azurite, which keeps them in a database).
    dir: Option<PathBuf>,
    scratch: TempDir,
}

impl Run {
    fn on_s3(server: &Server, prefix: &str) -> Run {
        Run {
            url: server.url(prefix),
            env: server.env(),
            dir: Some(server.dir(prefix)),
            scratch: tempfile::tempdir().unwrap(),
        }
    }

    fn on_azure(server: &Server, prefix: &str) -> Run {
        Run {
            url: server.url(prefix),
            env: server.env(),
            dir: None,
            scratch: tempfile::tempdir().unwrap(),
        }
    }

    fn in_folder(dir: &Path) -> Run {
        Run {
            url: dir.to_str().unwrap().to_owned(),
            env: Vec::new(),
            dir: Some(dir.to_owned()),
            scratch: tempfile::tempdir().unwrap(),
        }
    }

    fn dir(&self) -> &Path {
        self.dir.as_deref().expect("a run on disk")
    }

    fn selfplay(&self, args: &[&str]) -> Command {
        let mut command = Command::new(env!("CARGO_BIN_EXE_selfplay"));
        command.args(args).envs(self.env.iter().cloned());
        command
    }

    /// A learner of the test run (8 iterations of the tic-tac-toe preset, evaluated every 4),
    /// its log in the scratch folder.
    fn learner(&self, log: &str) -> Child {
        self.learner_of(CONFIG, log)
    }

    /// A learner of a run configured by `toml`.
    fn learner_of(&self, toml: &str, log: &str) -> Child {
        let config = self.scratch.path().join("config.toml");
        std::fs::write(&config, toml).unwrap();
        let work = self.scratch.path().join(format!("work-{log}"));
        let args = [
            "learner",
            "--run",
            &self.url,
            "--config",
            config.to_str().unwrap(),
            "--work",
            work.to_str().unwrap(),
            "--lease-seconds",
            "2",
        ];
        self.spawn(&args, log)
    }

    /// An actor named `id`, 25 games a chunk on one thread.
    fn actor(&self, id: &str, log: &str) -> Child {
        let cache = self.scratch.path().join(format!("cache-{log}"));
        let args = [
            "actor",
            "--run",
            &self.url,
            "--id",
            id,
            "--games",
            "25",
            "--threads",
            "1",
            "--cache",
            cache.to_str().unwrap(),
        ];
        self.spawn(&args, log)
    }

    fn spawn(&self, args: &[&str], log: &str) -> Child {
        let file = std::fs::File::create(self.log_path(log)).unwrap();
        self.selfplay(args)
            .stdout(Stdio::null())
            .stderr(file)
            .spawn()
            .unwrap()
    }

    fn log_path(&self, log: &str) -> PathBuf {
        self.scratch.path().join(format!("{log}.log"))
    }

    fn log(&self, log: &str) -> String {
        std::fs::read_to_string(self.log_path(log)).unwrap_or_default()
    }

    fn state(&self) -> Option<RunState> {
        let text = std::fs::read_to_string(self.dir().join("state.json")).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Waits until the run has checkpointed `iterations` iterations.
    fn wait_for(&self, iterations: u64, children: &mut [&mut Child]) {
        let started = Instant::now();
        while self.state().is_none_or(|s| s.iteration < iterations) {
            for child in children.iter_mut() {
                if let Some(status) = child.try_wait().unwrap() {
                    assert!(status.success(), "a role died: {status}\n{}", self.logs());
                }
            }
            let limit = Duration::from_secs(600);
            assert!(started.elapsed() < limit, "no progress\n{}", self.logs());
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    fn logs(&self) -> String {
        let mut text = String::new();
        for entry in std::fs::read_dir(self.scratch.path()).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "log") {
                let log = std::fs::read_to_string(&path).unwrap_or_default();
                let tail: Vec<&str> = log.lines().rev().take(15).collect();
                text += &format!("--- {}\n", path.display());
                for line in tail.into_iter().rev() {
                    text += &format!("{line}\n");
                }
            }
        }
        text
    }

    fn metrics(&self) -> Vec<IterationMetrics> {
        metrics::read(&self.dir().join("metrics.jsonl")).unwrap()
    }
}

/// The test run: the tic-tac-toe preset, 8 iterations (1,600 games; the preset plays
/// perfectly from its 5th), evaluated every 4.
const CONFIG: &str = "[game]\nname = \"tictactoe\"\n[run]\niterations = 8\n\
                      [evaluation]\nevery = 4\n";

fn finish(child: &mut Child, run: &Run, what: &str) {
    let status = child.wait().unwrap();
    assert!(status.success(), "{what}: {status}\n{}", run.logs());
}

/// The run's final checkpoint, with the preset's search at 400 simulations, draws every game
/// against the perfect player (which wins whenever it can) from the empty board.
fn assert_plays_perfectly(run: &Run) {
    let state = run.state().unwrap();
    let name = state.checkpoint.expect("a final checkpoint");
    let dir = run.dir().join("checkpoints").join(name);
    let game = TicTacToe::default();
    let meta = checkpoint::read_meta(&dir).unwrap();
    let device = rzero_engine::network::burn::tensor::Device::flex();
    let (net, _) = checkpoint::load(&dir, &game, &meta.net, &device).unwrap();
    let net = InferenceNet::from_net(&net, &device);
    let config = Config::preset(GameKind::TicTacToe, None).unwrap();
    let search = PlaySettings::new(&config.search).cheap;
    let mut az = net_bot(net, &game, search, 400).unwrap();
    let mut perfect = MinimaxBot::new(Some(7));
    let mut rng = SmallRng::seed_from_u64(3);
    let seats: [&mut dyn rzero_engine::contest::Contestant<TicTacToe>; 2] =
        [&mut BotSeat(&mut az), &mut BotSeat(&mut perfect)];
    let games = play_pairs(&game, seats, 20, 0, &mut rng);
    assert_eq!(mean_score(&games), 0.5, "the network lost to perfect play");
}

/// Every iteration has a metrics record of one iteration's games fed by actors, none damaged
/// (actors faster than the learner leave stale chunks, skipped), and no actor chunk was taken
/// in twice (the sources lists are disjoint).
fn assert_nothing_lost_or_doubled(run: &Run, iterations: u64, actors: u64) {
    let records = run.metrics();
    let mut last: Vec<&IterationMetrics> = Vec::new();
    for i in 0..iterations {
        let record = records.iter().rev().find(|r| r.iteration == i);
        last.push(record.unwrap_or_else(|| panic!("no metrics for iteration {i}")));
    }
    for r in &last {
        assert!(
            (200..225).contains(&r.games),
            "iteration {}: {} games",
            r.iteration,
            r.games
        );
        assert!(r.actors.is_some_and(|a| (1..=actors).contains(&a)), "{r:?}");
        assert!(
            r.staleness_mean.is_some() && r.staleness_max <= Some(4),
            "{r:?}"
        );
        assert!(r.chunks_skipped.is_some(), "{r:?}");
    }
    for log in ["learner", "learner2"] {
        let text = run.log(log);
        assert!(
            !text.contains("bad replay chunk") && !text.contains("is for"),
            "{text}"
        );
    }
    let mut seen = std::collections::HashSet::new();
    for i in 0..iterations {
        let path = run.dir().join(format!("replay/chunk-{i:06}.sources"));
        for name in std::fs::read_to_string(&path).unwrap().lines() {
            assert!(chunk_actor(name).is_some(), "{name}");
            assert!(seen.insert(name.to_owned()), "{name} taken in twice");
        }
    }
    let solved = last.iter().rev().find_map(|r| r.solver_optimal_share);
    assert!(
        solved.is_some_and(|s| s > 0.9),
        "raw policy optimal share {solved:?}"
    );
}

#[test]
fn a_learner_and_two_actor_processes_on_s3_reach_perfect_play() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let server = Server::s3();
    let run = Run::on_s3(&server, "ttt");
    let mut learner = run.learner("learner");
    let mut a = run.actor("a", "a");
    let mut b = run.actor("b", "b");
    finish(&mut learner, &run, "learner");
    finish(&mut a, &run, "actor a");
    finish(&mut b, &run, "actor b");
    assert_eq!(run.state().unwrap().iteration, 8);
    assert_nothing_lost_or_doubled(&run, 8, 2);
    let fed_by_both = run.metrics().iter().any(|r| r.actors == Some(2));
    assert!(fed_by_both, "{:?}", run.metrics());
    assert!(run.log("a").contains("the run is over"), "{}", run.log("a"));
    assert!(
        !run.dir().join("lease.json").exists(),
        "the lease is given up"
    );
    assert_plays_perfectly(&run);
}

#[test]
fn killed_actors_and_learners_and_a_stopped_store_lose_nothing() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut server = Server::s3();
    let run = Run::on_s3(&server, "faults");
    let mut learner = run.learner("learner");
    let mut a = run.actor("a", "a");
    let mut b = run.actor("b", "b");
    // An actor killed mid-chunk, and restarted under the same name.
    run.wait_for(2, &mut [&mut learner, &mut a, &mut b]);
    b.kill().unwrap();
    b.wait().unwrap();
    let mut b = run.actor("b", "b2");
    // The learner killed mid-iteration: a new one resumes once the lease expires.
    run.wait_for(3, &mut [&mut learner, &mut a, &mut b]);
    std::thread::sleep(Duration::from_millis(300));
    learner.kill().unwrap();
    learner.wait().unwrap();
    std::thread::sleep(Duration::from_secs(3));
    let mut learner = run.learner("learner2");
    // The store stopped for 4 seconds, then back on its port and folder.
    run.wait_for(5, &mut [&mut learner, &mut a, &mut b]);
    server.stop();
    std::thread::sleep(Duration::from_secs(4));
    server.resume();
    finish(&mut learner, &run, "resumed learner");
    finish(&mut a, &run, "actor a");
    finish(&mut b, &run, "restarted actor b");
    assert!(
        run.log("learner2").contains("resuming"),
        "{}",
        run.log("learner2")
    );
    let outage = run.log("learner2") + &run.log("a") + &run.log("b2");
    assert!(
        outage.contains("retrying"),
        "the outage was not seen\n{outage}"
    );
    assert_eq!(run.state().unwrap().iteration, 8);
    assert_nothing_lost_or_doubled(&run, 8, 2);
    assert_plays_perfectly(&run);
}

#[test]
fn a_second_learner_on_a_run_is_refused() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().unwrap();
    let run = Run::in_folder(&dir.path().join("run"));
    let mut first = run.learner("first");
    let started = Instant::now();
    while !run.dir().join("config.toml").exists() {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "{}",
            run.logs()
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let second: Output = run
        .selfplay(&["learner", "--run", &run.url, "--game", "tictactoe"])
        .output()
        .unwrap();
    first.kill().unwrap();
    first.wait().unwrap();
    let stderr = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("already has a learner"), "{stderr}");
}

#[test]
fn the_store_rides_out_an_s3_outage_and_skips_nothing() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let mut server = Server::s3();
    let url = server.url("objects");
    let store = Store::open_with(&url, server.env()).unwrap();
    store.put("a/x.bin", b"one".to_vec()).unwrap();
    assert_eq!(store.get("a/x.bin").unwrap().as_deref(), Some(&b"one"[..]));
    assert_eq!(store.get("a/none").unwrap(), None);
    assert_eq!(store.list("a").unwrap(), ["x.bin"]);
    assert!(server.dir("objects/a/x.bin").is_file());
    server.stop();
    let writer = std::thread::spawn(move || {
        store.put("a/y.bin", b"two".to_vec()).unwrap();
        store
    });
    std::thread::sleep(Duration::from_secs(3));
    server.resume();
    let store = writer.join().unwrap();
    assert_eq!(store.list("a").unwrap(), ["x.bin", "y.bin"]);
    store.delete("a/x.bin").unwrap();
    assert_eq!(store.list("a").unwrap(), ["y.bin"]);
}

#[test]
fn damaged_and_foreign_chunks_are_skipped_and_counted() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().unwrap();
    let run = Run::in_folder(&dir.path().join("run"));
    let actors = run.dir().join("replay/actors");
    std::fs::create_dir_all(&actors).unwrap();
    let c4 = rzero_games::connect4::Connect4::default();
    let foreign = common::random_samples(&c4, 2, 1);
    let spec = ChunkSpec::of(&c4);
    let bytes = encode_chunk(&spec, 0, &foreign).unwrap();
    std::fs::write(actors.join("c4.0000000000001.000000.bin"), bytes).unwrap();
    std::fs::write(
        actors.join("bad.0000000000001.000000.bin"),
        b"RZREPLAY garbage",
    )
    .unwrap();
    let toml = "[game]\nname = \"tictactoe\"\n[run]\niterations = 1\n\
                [selfplay]\ngames_per_iteration = 25\n";
    let mut learner = run.learner_of(toml, "learner");
    let mut actor = run.actor("a", "a");
    finish(&mut learner, &run, "learner");
    finish(&mut actor, &run, "actor");
    let records = run.metrics();
    let record = records.last().unwrap();
    assert_eq!(record.chunks_skipped, Some(2), "{record:?}");
    assert!(
        record.games >= 25 && record.games.is_multiple_of(25),
        "{record:?}"
    );
    assert_eq!(record.actors, Some(1), "{record:?}");
    let log = run.log("learner");
    assert!(log.contains("replay chunk is for connect4"), "{log}");
    assert!(log.contains("bad replay chunk"), "{log}");
}

/// A short run: 2 iterations of 50 games (two chunks of 25 from an actor).
const SHORT: &str = "[game]\nname = \"tictactoe\"\n[run]\niterations = 2\n\
                     [selfplay]\ngames_per_iteration = 50\n";

#[test]
fn a_learner_and_an_actor_on_azure_train_and_publish() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let server = Server::azure();
    let run = Run::on_azure(&server, "ttt");
    let mut learner = run.learner_of(SHORT, "learner");
    let mut actor = run.actor("a", "a");
    finish(&mut learner, &run, "learner");
    finish(&mut actor, &run, "actor");
    // Read back from the container, as a copy of the run out of it would.
    let store = Store::open_with(&run.url, server.env_in_process()).unwrap();
    let state: RunState =
        serde_json::from_slice(&store.get("state.json").unwrap().unwrap()).unwrap();
    assert_eq!(state.iteration, 2);
    let name = state.checkpoint.expect("a checkpoint");
    let latest = store.get("latest").unwrap().unwrap();
    assert_eq!(String::from_utf8_lossy(&latest).trim(), name);
    let files = store.list(&format!("checkpoints/{name}")).unwrap();
    assert!(files.iter().any(|f| f == "meta.json"), "{files:?}");
    let jsonl = run.scratch.path().join("metrics.jsonl");
    std::fs::write(&jsonl, store.get("metrics.jsonl").unwrap().unwrap()).unwrap();
    let records = metrics::read(&jsonl).unwrap();
    for i in 0..2 {
        let r = records.iter().rev().find(|r| r.iteration == i).unwrap();
        assert!(r.games >= 50 && r.actors == Some(1), "{r:?}");
        let sources = store
            .get(&format!("replay/chunk-{i:06}.sources"))
            .unwrap()
            .unwrap();
        let names = String::from_utf8(sources).unwrap();
        assert!(
            names.lines().all(|n| chunk_actor(n) == Some("a")),
            "{names}"
        );
    }
    assert_eq!(
        store.get("lease.json").unwrap(),
        None,
        "the lease is given up"
    );
}

/// Two learners of `run` started at the same moment: exactly one takes the lease, the other
/// refuses in one line.
fn assert_one_of_two_learners_starts(run: &Run) {
    let mut learners = [run.learner_of(SHORT, "one"), run.learner_of(SHORT, "two")];
    let started = Instant::now();
    let refused = loop {
        let exited: Vec<usize> = (0..2)
            .filter(|&i| learners[i].try_wait().unwrap().is_some())
            .collect();
        if let [i] = exited[..] {
            break i;
        }
        assert!(exited.is_empty(), "both stopped\n{}", run.logs());
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "neither refused\n{}",
            run.logs()
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    // The winner goes on (it waits for games that no actor plays) until stopped.
    std::thread::sleep(Duration::from_secs(1));
    let winner = 1 - refused;
    assert!(
        learners[winner].try_wait().unwrap().is_none(),
        "{}",
        run.logs()
    );
    learners[winner].kill().unwrap();
    learners[winner].wait().unwrap();
    let status = learners[refused].wait().unwrap();
    let log = run.log(["one", "two"][refused]);
    assert_eq!(status.code(), Some(1), "{log}");
    assert_eq!(log.lines().count(), 1, "{log}");
    assert!(log.contains("already has a learner"), "{log}");
}

#[test]
fn of_two_learners_started_at_once_on_a_folder_one_wins() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().unwrap();
    assert_one_of_two_learners_starts(&Run::in_folder(&dir.path().join("run")));
}

#[test]
fn of_two_learners_started_at_once_on_azure_one_wins() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let server = Server::azure();
    assert_one_of_two_learners_starts(&Run::on_azure(&server, "race"));
}

#[test]
fn resuming_with_a_different_config_is_refused_and_with_the_same_goes_on() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().unwrap();
    let run = Run::in_folder(&dir.path().join("run"));
    let one = "[game]\nname = \"tictactoe\"\n[run]\niterations = 1\n\
               [selfplay]\ngames_per_iteration = 25\n";
    let mut learner = run.learner_of(one, "first");
    let mut actor = run.actor("a", "a");
    finish(&mut learner, &run, "learner");
    finish(&mut actor, &run, "actor");
    let changed = format!("{one}[training]\nbatch_size = 17\n");
    let status = run.learner_of(&changed, "changed").wait().unwrap();
    let log = run.log("changed");
    assert_eq!(status.code(), Some(1), "{log}");
    assert_eq!(log.lines().count(), 1, "{log}");
    assert!(
        log.contains("training.batch_size = 64") && log.contains("sets 17"),
        "{log}"
    );
    // At once: the refused learner gave the lease up. The run's budget is spent.
    let mut same = run.learner_of(one, "same");
    finish(&mut same, &run, "the same config");
    assert!(run.log("same").contains("resuming"), "{}", run.log("same"));
}
