//! `selfplay learner --run URL`: the one trainer of a scaled-out run. It works on a local copy
//! of the run (created, or fetched from the store to resume), takes its games from the actors'
//! chunks, and uploads every chunk, metrics record and checkpoint as the training loop writes
//! them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use rzero_engine::hash::fnv1a64;
use rzero_engine::oracle::Oracle;
use rzero_engine::run::RunDir;
use rzero_games::WithGame;

use super::Ingest;
use super::lease::Lease;
use super::mirror::{Mirror, fetch_run, upload};
use crate::app::{for_game, run_training_loop};
use crate::config::{self, Config, Overrides};
use crate::error::Error;
use crate::iteration::AlphaZero;
use crate::rundir;
use crate::store::Store;
use crate::training_loop::TrainingRun;

/// What `selfplay learner` was asked to do.
#[derive(Clone, PartialEq, Debug)]
pub struct LearnerOptions {
    /// The run's URL.
    pub run: String,
    /// The local working copy (default: a folder under the system's temporary one).
    pub work: Option<PathBuf>,
    /// A (partial) TOML config over the game's preset, for a new run.
    pub config_file: Option<PathBuf>,
    /// Flags over it (on resuming: the budget and threads only).
    pub overrides: Overrides,
    /// The most iterations a sample's network may lag the one trained.
    pub max_staleness: u64,
    /// How long the lease outlives a learner that stopped renewing it.
    pub lease_ttl: Duration,
}

/// Runs the learner: takes the lease, creates or resumes the run, trains to the end of its
/// budget, gives the lease up.
pub fn run_learner(options: LearnerOptions, visible: bool) -> Result<(), Error> {
    let store = Arc::new(Store::open(&options.run)?);
    let lease = Lease::acquire(store.clone(), Store::open(&options.run)?, options.lease_ttl)?;
    let training_run = match open_run(&store, &options) {
        Ok(training_run) => training_run,
        Err(e) => {
            // Refused before training: the next learner need not wait for the lease.
            let _ = lease.release();
            return Err(e);
        }
    };
    let job = Learner {
        training_run,
        store,
        lease,
        max_staleness: options.max_staleness,
        visible,
    };
    for_game(&job.training_run.config.clone(), job)
}

/// The run in the store, created or resumed in a fresh working copy.
fn open_run(store: &Store, options: &LearnerOptions) -> Result<TrainingRun, Error> {
    let work = options.work.clone().unwrap_or_else(|| {
        let name = format!("rzero-learner-{:016x}", fnv1a64(options.run.as_bytes()));
        std::env::temp_dir().join(name)
    });
    clear_work(&work)?;
    match store.get("state.json")? {
        Some(state) => resume(store, &work, state, options),
        None => create(store, &work, options),
    }
}

/// Empties the working copy: the store is the truth. Refuses a folder that holds something
/// other than a run.
fn clear_work(work: &Path) -> Result<(), Error> {
    let io = |source| Error::Io {
        path: work.to_owned(),
        source,
    };
    if RunDir::open(work).is_ok() {
        std::fs::remove_dir_all(work).map_err(io)?;
    } else if work.exists() && std::fs::read_dir(work).map_err(io)?.next().is_some() {
        return Err(Error::Role(format!(
            "{}: the learner's working copy must be empty or an earlier copy of a run",
            work.display()
        )));
    }
    Ok(())
}

fn create(store: &Store, work: &Path, options: &LearnerOptions) -> Result<TrainingRun, Error> {
    let config = config::resolve(options.config_file.as_deref(), &options.overrides)?;
    let run = rundir::create(work, &config)?;
    upload(store, run.root(), &run.config_path())?;
    upload(store, run.root(), &run.state_path())?;
    eprintln!(
        "selfplay: learner: created run {} ({}, config hash {})",
        store.url(),
        config.game.name,
        config.hash_hex()
    );
    let state = rundir::initial_state(&config);
    Ok(TrainingRun { run, config, state })
}

fn resume(
    store: &Store,
    work: &Path,
    state: Vec<u8>,
    options: &LearnerOptions,
) -> Result<TrainingRun, Error> {
    fetch_run(store, work, state)?;
    let resumed = rundir::resume(work, &options.overrides)?;
    if let Some(file) = &options.config_file {
        same_run(store, &resumed.config, file, &options.overrides)?;
    }
    upload(store, work, &resumed.run.config_path())?;
    eprintln!(
        "selfplay: learner: resuming {} at iteration {}",
        store.url(),
        resumed.state.iteration + 1
    );
    Ok(TrainingRun {
        run: resumed.run,
        config: resumed.config,
        state: resumed.state,
    })
}

/// Refuses a `--config` on resuming unless it (with the flags) is the run's configuration, so a
/// changed file is never silently ignored; restarting a learner with its first arguments
/// passes.
fn same_run(store: &Store, run: &Config, file: &Path, overrides: &Overrides) -> Result<(), Error> {
    let given = config::resolve(Some(file), overrides)?;
    let Some((key, ours, theirs)) = first_difference(run, &given) else {
        return Ok(());
    };
    Err(Error::Role(format!(
        "{}: resuming a run with {key} = {ours}, but {} sets {theirs}; resume without --config \
         (--iterations, --hours and --threads still apply) or start a new run",
        store.url(),
        file.display()
    )))
}

/// The first key (dotted, in order) whose value differs between `a` and `b`, with both values
/// (`none` where one lacks it).
fn first_difference(a: &Config, b: &Config) -> Option<(String, String, String)> {
    let (a, b) = (flatten(a), flatten(b));
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    let value = |map: &BTreeMap<String, String>, key: &str| {
        map.get(key).cloned().unwrap_or_else(|| "none".into())
    };
    keys.into_iter()
        .find(|k| a.get(*k) != b.get(*k))
        .map(|k| (k.clone(), value(&a, k), value(&b, k)))
}

/// Every leaf of `config` as a dotted key and its TOML value.
fn flatten(config: &Config) -> BTreeMap<String, String> {
    fn walk(prefix: &str, table: &toml::Table, out: &mut BTreeMap<String, String>) {
        for (key, value) in table {
            let key = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            match value {
                toml::Value::Table(inner) => walk(&key, inner, out),
                leaf => {
                    out.insert(key, leaf.to_string());
                }
            }
        }
    }
    let table = toml::Table::try_from(config).expect("a Config always serializes to TOML");
    let mut out = BTreeMap::new();
    walk("", &table, &mut out);
    out
}

/// The learner's training, once the game is known.
struct Learner {
    training_run: TrainingRun,
    store: Arc<Store>,
    lease: Lease,
    max_staleness: u64,
    visible: bool,
}

impl<G: Oracle> WithGame<G> for Learner {
    type Output = Result<(), Error>;

    fn run(self, game: G) -> Result<(), Error> {
        let Learner {
            training_run,
            store,
            lease,
            max_staleness,
            visible,
        } = self;
        let checkpoint = training_run.run.state_checkpoint(&training_run.state)?;
        let next = training_run.state.iteration;
        let ingest = Ingest::new(store.clone(), &training_run.run, next, max_staleness)?;
        let alphazero = AlphaZero::new(&game, &training_run.config, checkpoint.as_deref())?
            .with_source(Box::new(ingest));
        let mut mirror = Mirror { store, lease };
        run_training_loop(&game, training_run, alphazero, &mut mirror, visible)?;
        mirror.lease.release()
    }
}
