//! Self-play: many games at once, each with its own search, their leaves pooled into one
//! evaluator call per step; the games split over threads, one evaluator each.
//!
//! Every move draws a full search (with root noise, recorded as a training sample) with
//! probability `full_search_fraction`, else a cheap one (no noise, not recorded): KataGo's
//! playout-cap randomization. Trees are reused between moves. A game may start after a few
//! random plies (`random_opening_plies`), and a share of games fork off earlier ones
//! (`fork_fraction`, see [`crate::fork`]).

use std::ops::Range;

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::opening::random_opening;
use rzero_engine::search::{Algorithm, Dirichlet, Search, SearchConfig, SearchError, SearchPool};
use rzero_engine::{Evaluator, Game, Player, Status, legal_mask};

use crate::config::{SearchKind, SearchSection};
use crate::fork::{ForkPoint, Forks};
use crate::replay::Sample;
use crate::timed::{EvalStats, Timed};

/// How every self-play move is searched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaySettings {
    /// A full search: noise on, its position becomes a sample.
    pub full: SearchConfig,
    /// A cheap search: no noise, not recorded.
    pub cheap: SearchConfig,
    /// Probability of a full search.
    pub full_fraction: f64,
    /// Plies played at temperature 1 (then 0).
    pub temperature_plies: usize,
    /// Most random plies (uniformly 0..=N per game) before a game's first search.
    pub random_opening_plies: usize,
    /// Share of new games that fork off an earlier game's position.
    pub fork_fraction: f64,
}

impl PlaySettings {
    /// The settings of a `[search]` section.
    pub fn new(s: &SearchSection) -> PlaySettings {
        let algorithm = match s.kind {
            SearchKind::Puct => Algorithm::Puct {
                c_puct: s.c_puct as f32,
                fpu_reduction: s.fpu_reduction as f32,
            },
            SearchKind::Gumbel => Algorithm::Gumbel {
                considered: s.gumbel_m,
                c_visit: s.gumbel_c_visit as f32,
                c_scale: s.gumbel_c_scale as f32,
            },
        };
        let alpha = s.dirichlet_alpha as f32;
        let full = SearchConfig {
            leaves_per_batch: s.leaves_per_batch,
            virtual_loss: s.virtual_loss as f32,
            root_noise: true,
            solver: s.solver,
            // A fixed concentration: clip both ends to the configured alpha.
            dirichlet: Dirichlet {
                total_alpha: alpha,
                min_alpha: alpha,
                max_alpha: alpha,
                weight: s.dirichlet_weight as f32,
            },
            ..SearchConfig::new(algorithm, s.simulations as u32)
        };
        let cheap = SearchConfig {
            root_noise: false,
            ..SearchConfig::new(algorithm, s.cheap_simulations as u32)
        };
        let cheap = SearchConfig {
            leaves_per_batch: full.leaves_per_batch,
            virtual_loss: full.virtual_loss,
            solver: full.solver,
            ..cheap
        };
        PlaySettings {
            full,
            cheap,
            full_fraction: s.full_search_fraction,
            temperature_plies: s.temperature_plies,
            random_opening_plies: s.random_opening_plies,
            fork_fraction: s.fork_fraction,
        }
    }
}

/// One finished self-play game.
#[derive(Clone, Debug, PartialEq)]
pub struct SelfPlayGame {
    /// The game's id (unique within the run).
    pub id: u64,
    /// Its recorded positions, in play order, with `z` filled in.
    pub samples: Vec<Sample>,
    /// Plies played.
    pub plies: u64,
    /// How it ended.
    pub status: Status,
}

/// What a batch of self-play produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SelfPlayOutput {
    /// The games, by id.
    pub games: Vec<SelfPlayGame>,
    /// The evaluators' tallies, summed over threads.
    pub stats: EvalStats,
}

/// A game in progress: its id, this move's kind, the recorded positions with their movers and
/// the position it will offer as a fork.
struct Slot<G> {
    id: u64,
    full: bool,
    plies: u64,
    pending: Vec<(Sample, Player)>,
    fork: ForkPoint<G>,
}

impl<G: Game> Slot<G> {
    /// Game `id`, starting from `start` (which counts in its plies).
    fn new(id: u64, start: &G) -> Slot<G> {
        Slot {
            id,
            full: false,
            plies: start.ply() as u64,
            pending: Vec::new(),
            fork: ForkPoint::default(),
        }
    }
}

/// The start of a new game: a fork of an earlier game's position, or `game` after a random
/// number of random plies.
fn game_start<G: Game>(
    game: &G,
    settings: &PlaySettings,
    forks: &mut Forks<G>,
    rng: &mut SmallRng,
) -> G {
    if let Some(start) = forks.start(rng) {
        return start;
    }
    let game = &game.selfplay_start(rng);
    if settings.random_opening_plies == 0 {
        return game.clone(); // leaves the random stream as it was without openings
    }
    let plies = rng.random_range(0..=settings.random_opening_plies);
    random_opening(game, plies, rng)
}

/// Plays the games `ids` from `game`, split over one thread per evaluator, `parallel` games in
/// flight in all; `seed` makes it reproducible. `on_game` gets each finished game's sample count.
pub fn play_games<G, E>(
    game: &G,
    settings: &PlaySettings,
    ids: Range<u64>,
    parallel: usize,
    evaluators: Vec<E>,
    seed: u64,
    on_game: &(dyn Fn(usize) + Sync),
) -> Result<SelfPlayOutput, SearchError>
where
    G: Game,
    E: Evaluator<G> + Send,
{
    let threads = evaluators.len().max(1) as u64;
    let per_thread = parallel.div_ceil(threads as usize).max(1);
    let total = ids.end - ids.start;
    let share = |t: u64| ids.start + total * t / threads..ids.start + total * (t + 1) / threads;
    let mut seeds = SmallRng::seed_from_u64(seed);
    let jobs: Vec<(Range<u64>, u64, E)> = evaluators
        .into_iter()
        .enumerate()
        .map(|(t, e)| (share(t as u64), seeds.random(), e))
        .collect();
    let results: Vec<Result<(Vec<SelfPlayGame>, EvalStats), SearchError>> = if jobs.len() == 1 {
        jobs.into_iter()
            .map(|(r, s, e)| play_thread(game, settings, r, per_thread, e, s, on_game))
            .collect()
    } else {
        std::thread::scope(|scope| {
            let handles: Vec<_> = jobs
                .into_iter()
                .map(|(r, s, e)| {
                    scope.spawn(move || play_thread(game, settings, r, per_thread, e, s, on_game))
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("a self-play thread panicked"))
                .collect()
        })
    };
    let mut played = SelfPlayOutput::default();
    for result in results {
        let (games, stats) = result?;
        played.games.extend(games);
        played.stats = played.stats.merge(stats);
    }
    Ok(played)
}

/// One thread's share: `parallel` games at once through a [`SearchPool`].
fn play_thread<G: Game, E: Evaluator<G>>(
    game: &G,
    settings: &PlaySettings,
    ids: Range<u64>,
    parallel: usize,
    evaluator: E,
    seed: u64,
    on_game: &(dyn Fn(usize) + Sync),
) -> Result<(Vec<SelfPlayGame>, EvalStats), SearchError> {
    let mut evaluator = Timed::new(evaluator);
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut next = ids.clone();
    let mut searches = Vec::new();
    let mut slots = Vec::new();
    let mut forks = Forks::new(settings.fork_fraction, parallel);
    for id in next.by_ref().take(parallel) {
        let start = game_start(game, settings, &mut forks, &mut rng);
        let mut search = Search::new(start.clone(), settings.full)?;
        let mut slot = Slot::new(id, &start);
        begin_move(&mut search, &mut slot, settings, &mut rng)?;
        searches.push(search);
        slots.push(slot);
    }
    let mut pool = SearchPool::new();
    let mut records = Vec::with_capacity((ids.end - ids.start) as usize);
    while !searches.is_empty() {
        let leaves = pool.step(&mut searches, &mut evaluator)?;
        let mut moved = false;
        let mut i = 0;
        while i < searches.len() {
            if !searches[i].is_done() {
                i += 1;
                continue;
            }
            moved = true;
            let forking = forks.enabled();
            if let Some(record) = play_move(&mut searches[i], &mut slots[i], forking, &mut rng)? {
                on_game(record.samples.len());
                records.push(record);
                match next.next() {
                    Some(id) => {
                        let start = game_start(game, settings, &mut forks, &mut rng);
                        let done = std::mem::replace(&mut slots[i], Slot::new(id, &start));
                        forks.push(done.fork);
                        searches[i].set_root(start)?;
                    }
                    None => {
                        searches.swap_remove(i);
                        slots.swap_remove(i);
                        continue;
                    }
                }
            }
            begin_move(&mut searches[i], &mut slots[i], settings, &mut rng)?;
            i += 1;
        }
        if leaves == 0 && !moved {
            let why = "self-play stalled: no search gathered leaves or finished";
            return Err(SearchError::InvalidConfig(why.into()));
        }
    }
    records.sort_by_key(|r| r.id);
    Ok((records, evaluator.stats))
}

/// Draws this move's kind (full or cheap), temperature and seed.
fn begin_move<G: Game>(
    search: &mut Search<G>,
    slot: &mut Slot<G>,
    settings: &PlaySettings,
    rng: &mut SmallRng,
) -> Result<(), SearchError> {
    slot.full = settings.full_fraction >= 1.0 || rng.random::<f64>() < settings.full_fraction;
    let base = if slot.full {
        settings.full
    } else {
        settings.cheap
    };
    let early = search.root().ply() < settings.temperature_plies;
    search.set_config(SearchConfig {
        temperature: if early { 1.0 } else { 0.0 },
        seed: rng.random(),
        ..base
    })
}

/// Records the finished search's position (if full), offers it as a fork point (if `forking`)
/// and plays its move; returns the game's record once it is over.
fn play_move<G: Game>(
    search: &mut Search<G>,
    slot: &mut Slot<G>,
    forking: bool,
    rng: &mut SmallRng,
) -> Result<Option<SelfPlayGame>, SearchError> {
    let result = search.result()?;
    if forking {
        slot.fork.offer(search.root(), result.action, rng);
    }
    if slot.full {
        let root = search.root();
        slot.pending.push((
            sample_of(root, result.policy, result.value, slot.id),
            root.to_move(),
        ));
    }
    search.advance(result.action)?;
    slot.plies += 1;
    let status = search.root().status();
    if !status.is_over() {
        return Ok(None);
    }
    let end = search.root();
    let (ownership, score) = (end.final_ownership(), end.final_score());
    let samples = std::mem::take(&mut slot.pending)
        .into_iter()
        .map(|(mut sample, mover)| {
            sample.z = status.value_for(mover).unwrap_or(0.0);
            // Targets for the side to move: the first player's, or their negation.
            let sign = mover.sign();
            if let Some(owners) = &ownership {
                sample.ownership = owners.iter().map(|&o| sign * o).collect();
            }
            sample.score = score.map(|s| f32::from(sign) * s);
            sample
        })
        .collect();
    Ok(Some(SelfPlayGame {
        id: slot.id,
        samples,
        plies: slot.plies,
        status,
    }))
}

/// A sample of `position` with `policy` and `root_value`; `z` is filled in at the game's end.
fn sample_of<G: Game>(position: &G, policy: Vec<f32>, root_value: f32, id: u64) -> Sample {
    let mut planes = vec![0.0; position.shape().len()];
    position.encode(&mut planes);
    let mut mask = vec![false; position.num_actions()];
    legal_mask(position, &mut mask, &mut Vec::new());
    Sample::new(
        &planes,
        &mask,
        policy,
        0.0,
        root_value,
        id,
        position.ply() as u32,
    )
}
