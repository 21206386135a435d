//! The learner's source of games: the actors' chunks in the store, taken in once each.
//!
//! Each iteration takes in as many games as a single-process iteration plays
//! (`selfplay.games_per_iteration`, in whole chunks), those of the newest networks first,
//! waiting for them if need be; arrived chunks it does not need wait for the next iteration.
//! It records the chunks it took in or skipped in `replay/chunk-NNNNNN.sources`, so a resumed
//! learner takes in neither less nor more. A damaged chunk, one of another game, or one played
//! by a network more than `max_staleness` iterations old is skipped and counted, never trained
//! on: actors that outpace the learner show as stale chunks skipped.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use rzero_engine::network::InferenceNet;
use rzero_engine::run::RunDir;
use rzero_engine::run::metrics::IterationMetrics;
use rzero_engine::{Game, atomic};

use super::{ACTOR_CHUNKS, chunk_actor};
use crate::iteration::{GameSource, Gathered};
use crate::iteration::{IterationContext, IterationError};
use crate::replay::{Sample, decode_chunk};
use crate::store::Store;

/// The actor chunks of a run, as the learner takes them in.
pub struct Ingest {
    store: Arc<Store>,
    /// Chunks taken in (or skipped), by the iteration that took them.
    taken: BTreeMap<u64, Vec<String>>,
    /// The same, with the chunks read and waiting (`pending`).
    seen: BTreeSet<String>,
    /// Chunks read but not yet taken in: (name, network version, samples).
    pending: Vec<(String, u64, Vec<Sample>)>,
    max_staleness: u64,
}

/// The longest pause between two looks for new chunks.
const MAX_POLL: Duration = Duration::from_secs(2);

/// `replay/chunk-000012.sources`: the actor chunks iteration 12 took in.
pub fn sources_path(run: &RunDir, iteration: u64) -> PathBuf {
    run.chunk_path(iteration).with_extension("sources")
}

impl Ingest {
    /// The source of the run in `store`, whose local copy `run` resumes at iteration `next`:
    /// the chunks that iterations before it took in are not taken again.
    pub fn new(
        store: Arc<Store>,
        run: &RunDir,
        next: u64,
        max_staleness: u64,
    ) -> Result<Ingest, IterationError> {
        let mut taken = BTreeMap::new();
        for i in 0..next {
            let path = sources_path(run, i);
            match std::fs::read_to_string(&path) {
                Ok(text) => {
                    taken.insert(i, text.lines().map(str::to_owned).collect());
                }
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(source) => return Err(IterationError::Io { path, source }),
            }
        }
        let seen = taken.values().flatten().cloned().collect();
        Ok(Ingest {
            store,
            taken,
            seen,
            pending: Vec::new(),
            max_staleness,
        })
    }

    /// Removes the chunks taken in by iterations before `checkpointed` (whose checkpoints hold
    /// what they taught): the store keeps only what a resumed learner may still need.
    fn collect_garbage(&mut self, checkpointed: u64) -> Result<(), IterationError> {
        let done: Vec<u64> = self.taken.range(..checkpointed).map(|(&i, _)| i).collect();
        for i in done {
            for name in self.taken.remove(&i).unwrap_or_default() {
                self.store.delete(&format!("{ACTOR_CHUNKS}/{name}"))?;
            }
        }
        Ok(())
    }
}

/// What one iteration took in.
#[derive(Default)]
struct Intake {
    names: Vec<String>,
    samples: Vec<Sample>,
    games: HashMap<(usize, u64), (u32, u32, f32)>,
    actors: BTreeSet<String>,
    staleness: Vec<u64>,
    skipped: u64,
}

impl Intake {
    /// Adds the samples of chunk `name`, played `staleness` iterations ago by `actor`.
    fn add(&mut self, name: &str, actor: &str, staleness: u64, samples: Vec<Sample>) {
        self.names.push(name.to_owned());
        let index = self.names.len();
        self.actors.insert(actor.to_owned());
        for s in &samples {
            // (first ply, last ply, outcome at the first ply) of each game.
            let game = self
                .games
                .entry((index, s.game_id))
                .or_insert((s.ply, s.ply, s.z));
            if s.ply < game.0 {
                (game.0, game.2) = (s.ply, s.z);
            }
            game.1 = game.1.max(s.ply);
        }
        self.staleness
            .extend(std::iter::repeat_n(staleness, samples.len()));
        self.samples.extend(samples);
    }

    /// Records chunk `name` as skipped, saying `why`.
    fn skip<G: Game>(&mut self, name: &str, why: &str, ctx: &IterationContext<'_, G>) {
        self.names.push(name.to_owned());
        self.skipped += 1;
        ctx.progress
            .println(&format!("selfplay: warning: skipping {why}"));
    }

    /// Game counts and outcomes (the side to move at a game's first sample is the first
    /// player on even plies), staleness, actors and skipped chunks.
    fn metrics(&self, seconds: f64) -> (IterationMetrics, u64) {
        let mut m = IterationMetrics {
            selfplay_seconds: Some(seconds),
            games: self.games.len() as u64,
            actors: Some(self.actors.len() as u64),
            chunks_skipped: Some(self.skipped),
            ..IterationMetrics::default()
        };
        let mut plies = 0;
        for &(first, last, z) in self.games.values() {
            plies += u64::from(last - first + 1);
            let first_player = if first % 2 == 0 { z } else { -z };
            match first_player {
                z if z > 0.0 => m.first_wins += 1,
                z if z < 0.0 => m.second_wins += 1,
                _ => m.draws += 1,
            }
        }
        if !self.staleness.is_empty() {
            let sum: u64 = self.staleness.iter().sum();
            m.staleness_mean = Some(sum as f64 / self.staleness.len() as f64);
            m.staleness_max = self.staleness.iter().copied().max();
        }
        (m, plies)
    }
}

impl<G: Game> GameSource<G> for Ingest {
    fn gather(
        &mut self,
        _net: &InferenceNet,
        ctx: &IterationContext<'_, G>,
    ) -> Result<Gathered, IterationError> {
        let started = Instant::now();
        self.collect_garbage(ctx.iteration)?;
        let want = ctx.config.selfplay.games_per_iteration;
        let mut intake = Intake::default();
        let mut pause = Duration::from_millis(50);
        let mut waiting_since = Instant::now();
        loop {
            let fresh: Vec<String> = self
                .store
                .list(ACTOR_CHUNKS)?
                .into_iter()
                .filter(|n| chunk_actor(n).is_some() && !self.seen.contains(n))
                .collect();
            let arrived = !fresh.is_empty();
            for name in fresh {
                self.read(&name, ctx, &mut intake)?;
            }
            self.take_newest(ctx, &mut intake, want);
            let samples = intake.samples.len() as u64;
            ctx.progress.games(intake.games.len() as u64, samples);
            if intake.games.len() >= want {
                break;
            }
            if arrived {
                pause = Duration::from_millis(50);
                continue;
            }
            if waiting_since.elapsed() > Duration::from_secs(60) {
                ctx.progress.println(&format!(
                    "selfplay: iteration {}: waiting for actors ({} of {want} games)",
                    ctx.iteration + 1,
                    intake.games.len()
                ));
                waiting_since = Instant::now();
            }
            std::thread::sleep(pause);
            pause = (pause * 2).min(MAX_POLL);
        }
        let path = sources_path(ctx.run, ctx.iteration);
        let mut list = intake.names.join("\n");
        list.push('\n');
        atomic::write(&path, list.as_bytes()).map_err(|source| IterationError::Io {
            path: path.clone(),
            source,
        })?;
        self.taken
            .insert(ctx.iteration, std::mem::take(&mut intake.names));
        let (metrics, plies) = intake.metrics(started.elapsed().as_secs_f64());
        Ok(Gathered {
            metrics,
            plies,
            samples: intake.samples,
        })
    }

    fn overlaps(&self, _: &crate::Config) -> bool {
        false
    }
}

impl Ingest {
    /// Reads the chunk `name` into the pending ones, or skips and counts it (with a warning)
    /// when it cannot be trained on.
    fn read<G: Game>(
        &mut self,
        name: &str,
        ctx: &IterationContext<'_, G>,
        intake: &mut Intake,
    ) -> Result<(), IterationError> {
        let key = format!("{ACTOR_CHUNKS}/{name}");
        self.seen.insert(name.to_owned());
        let Some(bytes) = self.store.get(&key)? else {
            return Ok(()); // removed since it was listed
        };
        let shown = Path::new(self.store.url()).join(&key);
        match decode_chunk(&bytes, ctx.window.spec(), &shown) {
            Err(e) => intake.skip(name, &e.to_string(), ctx),
            Ok(chunk) => {
                let version = chunk.header.iteration;
                self.pending.push((name.to_owned(), version, chunk.samples));
            }
        }
        Ok(())
    }

    /// Takes pending chunks in, newest network first, until `want` games are in; skips those
    /// too stale to train on.
    fn take_newest<G: Game>(
        &mut self,
        ctx: &IterationContext<'_, G>,
        intake: &mut Intake,
        want: usize,
    ) {
        // Oldest first, so that the newest are popped first.
        self.pending
            .sort_by_key(|(name, version, _)| (*version, name.clone()));
        let bound = self.max_staleness;
        let url = self.store.url().to_owned();
        for (name, version, _) in self.pending.iter() {
            let staleness = ctx.iteration.saturating_sub(*version);
            if staleness > bound {
                let why = format!(
                    "{url}/{ACTOR_CHUNKS}/{name}: played by the network of iteration {version}, \
                     {staleness} iterations old (at most {bound} are trained on)"
                );
                intake.skip(name, &why, ctx);
            }
        }
        self.pending
            .retain(|(_, version, _)| ctx.iteration.saturating_sub(*version) <= bound);
        while intake.games.len() < want {
            let Some((name, version, samples)) = self.pending.pop() else {
                break;
            };
            let actor = chunk_actor(&name).expect("pending chunks are actor chunks");
            let staleness = ctx.iteration.saturating_sub(version);
            intake.add(&name, actor, staleness, samples);
        }
    }
}
