//! `selfplay actor --run URL`: plays games for a scaled-out run. Between chunks it reads the
//! run's state (stopping when the run's budget is spent) and `latest`, and switches to a new
//! checkpoint when one appears; it plays at most one iteration's games with each network; each chunk is put whole under a name no other actor or session
//! uses, so a killed actor loses only the games in flight.

use std::path::PathBuf;
use std::time::Duration;

use rzero_engine::hash::fnv1a64;
use rzero_engine::network::{InferenceNet, NetConfig, Trainer, checkpoint};
use rzero_engine::oracle::Oracle;
use rzero_engine::run::RunState;
use rzero_games::WithGame;

use super::lease::hostname;
use super::{ACTOR_CHUNKS, chunk_name, is_actor_id, now_ms};
use crate::app::for_game;
use crate::budget::RunBudget;
use crate::config::Config;
use crate::error::Error;
use crate::iteration::IterationError;
use crate::iteration::{play_batch, train_config};
use crate::progress::Progress;
use crate::replay::{ChunkSpec, encode_chunk};
use crate::seed::{self, Stream};
use crate::store::Store;
use crate::training_loop::fresh_dir;

/// What `selfplay actor` was asked to do (its flags).
#[derive(Clone, PartialEq, Debug, clap::Args)]
pub struct ActorOptions {
    /// The run: a folder, file://PATH, s3://BUCKET/PREFIX, gs://BUCKET/PREFIX or
    /// az://CONTAINER/PREFIX.
    #[arg(long, value_name = "URL")]
    pub run: String,
    /// The actor's name (letters, digits, '-', '_'; default: the host name).
    #[arg(long)]
    pub id: Option<String>,
    /// Games per chunk uploaded (default: the run's selfplay.parallel_games).
    #[arg(long)]
    pub games: Option<usize>,
    /// Stop after this many chunks (default: when the run's budget is spent).
    #[arg(long)]
    pub chunks: Option<u64>,
    /// Worker threads (default: the run's selfplay.threads).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Where the checkpoint playing is fetched to, emptied for each new one (default: under
    /// the temporary folder).
    #[arg(long, value_name = "DIR")]
    pub cache: Option<PathBuf>,
}

/// How often an actor looks for a run that does not exist yet.
const WAIT_FOR_RUN: Duration = Duration::from_millis(500);

/// How often an actor that has played its share with a network looks for the next one.
const WAIT_FOR_NETWORK: Duration = Duration::from_millis(100);

/// Runs the actor until the run's budget is spent (or `--chunks` are played).
pub fn run_actor(options: ActorOptions) -> Result<(), Error> {
    let id = options.id.clone().unwrap_or_else(hostname);
    if !is_actor_id(&id) {
        return Err(Error::Role(format!(
            "--id {id:?}: use 1 to 64 letters, digits, '-' or '_'"
        )));
    }
    let store = Store::open(&options.run)?;
    let mut config = wait_for_config(&store)?;
    if let Some(threads) = options.threads {
        config.selfplay.threads = threads.max(1);
    }
    let games = options
        .games
        .unwrap_or(config.selfplay.parallel_games)
        .max(1) as u64;
    let actor = Actor {
        id,
        store,
        options,
        config: config.clone(),
        session: now_ms(),
        games,
    };
    for_game(&config, actor)
}

/// The run's configuration, once a learner has created it.
fn wait_for_config(store: &Store) -> Result<Config, Error> {
    let mut told = false;
    loop {
        if let Some(bytes) = store.get("config.toml")? {
            let text = String::from_utf8_lossy(&bytes);
            let path = PathBuf::from(format!("{}/config.toml", store.url()));
            return Ok(Config::from_toml(&text, &path)?);
        }
        if !told {
            eprintln!(
                "selfplay: actor: waiting for a learner to create {}",
                store.url()
            );
            told = true;
        }
        super::heartbeat();
        std::thread::sleep(WAIT_FOR_RUN);
    }
}

struct Actor {
    id: String,
    store: Store,
    options: ActorOptions,
    config: Config,
    /// When it started: its chunks' session, so a restarted actor never reuses a name.
    session: u64,
    /// Games per chunk.
    games: u64,
}

/// The network an actor plays with.
struct Playing {
    /// The checkpoint's name, `None` for the run's initial network.
    checkpoint: Option<String>,
    net: InferenceNet,
    /// Iterations trained into it: what its chunks record.
    version: u64,
}

impl<G: Oracle> WithGame<G> for Actor {
    type Output = Result<(), Error>;

    fn run(self, game: G) -> Result<(), Error> {
        let config = &self.config;
        let net_config = NetConfig::for_game(&game, config.network);
        let lr = config.training.learning_rate;
        let initial = Trainer::new(net_config, train_config(config, lr), config.run.seed)
            .map_err(IterationError::from)?
            .network();
        let mut playing = Playing {
            checkpoint: None,
            net: initial,
            version: 0,
        };
        let played = self.play(&game, &net_config, &mut playing);
        if self.options.cache.is_none() {
            let _ = std::fs::remove_dir_all(self.cache()); // a temporary folder of ours
        }
        played
    }
}

impl Actor {
    /// Plays chunks until the run is over or `--chunks` are played.
    fn play<G: Oracle>(
        &self,
        game: &G,
        net_config: &NetConfig,
        playing: &mut Playing,
    ) -> Result<(), Error> {
        let (job, config, games) = (self, &self.config, self.games);
        let spec = ChunkSpec::of(game);
        let budget = RunBudget::new(config.run.iterations, config.run.hours);
        let progress = Progress::new(budget, false);
        // Games played with the current network: an actor plays at most one iteration's worth
        // with each, then waits for the next (what the learner cannot use soon goes stale).
        let (mut version, mut with_version) = (playing.version, 0);
        let mut seq = 0;
        loop {
            if job.options.chunks.is_some_and(|n| seq >= n) || job.run_is_over(&budget)? {
                break;
            }
            super::heartbeat();
            job.refresh(game, net_config, playing)?;
            if playing.version != version {
                (version, with_version) = (playing.version, 0);
            }
            if with_version >= config.selfplay.games_per_iteration as u64 {
                std::thread::sleep(WAIT_FOR_NETWORK);
                continue;
            }
            let stream = config.run.seed ^ fnv1a64(job.id.as_bytes()) ^ job.session;
            let mut rng = seed::rng(stream, seq, Stream::SelfPlay);
            let first = seq << 24;
            let ids = first..first + games;
            let (played, seconds) =
                play_batch(game, config, &playing.net, &mut rng, ids, &progress)?;
            let samples: Vec<_> = played.games.into_iter().flat_map(|g| g.samples).collect();
            let bytes = encode_chunk(&spec, playing.version, &samples)?;
            let name = chunk_name(&job.id, job.session, seq);
            job.store.put(&format!("{ACTOR_CHUNKS}/{name}"), bytes)?;
            eprintln!(
                "selfplay: actor {}: {name}: {games} games, {} samples, network {} ({seconds:.3}s)",
                job.id,
                samples.len(),
                playing.version
            );
            with_version += games;
            seq += 1;
        }
        Ok(())
    }

    /// Where the checkpoint playing is fetched to.
    fn cache(&self) -> PathBuf {
        self.options.cache.clone().unwrap_or_else(|| {
            std::env::temp_dir().join(format!("rzero-actor-{}-{}", self.id, std::process::id()))
        })
    }

    /// Whether the learner has spent the run's budget.
    fn run_is_over(&self, budget: &RunBudget) -> Result<bool, Error> {
        let Some(bytes) = self.store.get("state.json")? else {
            return Ok(false);
        };
        let state: RunState = serde_json::from_slice(&bytes)
            .map_err(|e| Error::Role(format!("{}/state.json: {e}", self.store.url())))?;
        let over = budget.is_spent(&state);
        if over {
            eprintln!(
                "selfplay: actor {}: the run is over ({} iterations)",
                self.id, state.iteration
            );
        }
        Ok(over)
    }

    /// Switches to the run's latest checkpoint if it is not the one playing.
    fn refresh<G: Oracle>(
        &self,
        game: &G,
        net_config: &NetConfig,
        playing: &mut Playing,
    ) -> Result<(), Error> {
        let Some(bytes) = self.store.get("latest")? else {
            return Ok(());
        };
        let name = String::from_utf8_lossy(&bytes).trim().to_owned();
        if playing.checkpoint.as_deref() == Some(name.as_str()) || name.contains(['/', '\\']) {
            return Ok(());
        }
        // The cache holds the checkpoint playing: the one before goes.
        let dir = self.cache();
        fresh_dir(&dir)?;
        let prefix = format!("checkpoints/{name}");
        for file in self.store.list(&prefix)? {
            if let Some(bytes) = self.store.get(&format!("{prefix}/{file}"))? {
                let path = dir.join(&file);
                std::fs::write(&path, bytes).map_err(|source| Error::Io { path, source })?;
            }
        }
        let device = playing.net.device().clone();
        let (net, meta) = checkpoint::load(&dir, game, net_config, &device).map_err(|source| {
            IterationError::Checkpoint {
                path: dir.clone(),
                source,
            }
        })?;
        *playing = Playing {
            checkpoint: Some(name),
            net: InferenceNet::from_net(&net, &device),
            version: meta.iteration + 1,
        };
        Ok(())
    }
}
