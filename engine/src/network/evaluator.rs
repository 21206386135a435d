//! The network as the search's [`Evaluator`]: batched, masked, cached.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

use crate::evaluators::{AuxiliaryHeads, Evaluator};
use crate::game::{Action, Game};
use crate::symmetry::Symmetry;

use super::cache::EvalCache;
use super::error::NetError;
use super::infer::InferenceNet;

/// Which of the game's symmetries a [`NetEvaluator`] shows the network a position under (the
/// symmetry is undone on the priors).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SymmetryUse {
    /// The position as it is.
    #[default]
    Identity,
    /// A random symmetry per evaluation, which averages out the network's orientation biases
    /// over a search at no cost (KataGo's default).
    Random,
    /// Every symmetry, priors and values averaged: an ensemble of the network's views, at one
    /// forward row per symmetry (2 in connect-four, 8 in tic-tac-toe and Go).
    Average,
}

/// How a [`NetEvaluator`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EvalOptions {
    /// Entries in the evaluation cache; 0 disables it.
    pub cache_size: usize,
    /// The symmetries positions are evaluated under.
    pub symmetry: SymmetryUse,
    /// Seed for the symmetry choice.
    pub seed: u64,
    /// Threads a batch is split over ([`InferenceNet::predict_threads`]).
    pub threads: usize,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            cache_size: 1 << 16,
            symmetry: SymmetryUse::Identity,
            seed: 0,
            threads: 1,
        }
    }
}

/// One row of the network's input: the position it shows, under which symmetry.
#[derive(Clone, Copy)]
struct Pending {
    index: usize,
    symmetry: usize,
    key: u64,
}

/// Evaluates positions of `G` with an [`InferenceNet`]: one forward pass per batch, illegal moves
/// masked before the softmax, values from the side to move's view.
pub struct NetEvaluator<G: Game> {
    net: InferenceNet,
    symmetries: Vec<Symmetry>,
    options: EvalOptions,
    rng: SmallRng,
    cache: Option<EvalCache>,
    pending: Vec<Pending>,
    legal: Vec<Action>,
    scratch: Vec<f32>,
    input: Vec<f32>,
    probs: Vec<f32>,
    _game: std::marker::PhantomData<fn() -> G>,
}

impl<G: Game> NetEvaluator<G> {
    /// An evaluator of `net` for games shaped like `game`; fails if the network was built for
    /// another input shape or action space.
    pub fn new(net: InferenceNet, game: &G, options: EvalOptions) -> Result<Self, NetError> {
        check_fits(&net, game)?;
        let symmetries = match options.symmetry {
            SymmetryUse::Identity => {
                vec![Symmetry::identity(game.shape().cells(), game.num_actions())]
            }
            SymmetryUse::Random | SymmetryUse::Average => game.symmetries(),
        };
        let cache = (options.cache_size > 0)
            .then(|| EvalCache::new(options.cache_size, game.num_actions()));
        Ok(NetEvaluator {
            net,
            symmetries,
            options,
            rng: SmallRng::seed_from_u64(options.seed),
            cache,
            pending: Vec::new(),
            legal: Vec::new(),
            scratch: vec![0.0; game.shape().len()],
            input: Vec::new(),
            probs: vec![0.0; game.num_actions()],
            _game: std::marker::PhantomData,
        })
    }

    /// Swaps in new weights (of the same architecture) and empties the cache.
    pub fn set_network(&mut self, net: InferenceNet) -> Result<(), NetError> {
        if net.config() != self.net.config() {
            return Err(NetError::Mismatch(format!(
                "new network has {}, the evaluator runs {}",
                net.config().describe_tower(),
                self.net.config().describe_tower()
            )));
        }
        self.net = net;
        if let Some(cache) = &mut self.cache {
            cache.clear();
        }
        Ok(())
    }

    /// The network being run.
    pub fn network(&self) -> &InferenceNet {
        &self.net
    }

    /// The options it was built with.
    pub fn options(&self) -> EvalOptions {
        self.options
    }

    /// Cache `(hits, lookups)`; `(0, 0)` without a cache.
    pub fn cache_stats(&self) -> (u64, u64) {
        self.cache.as_ref().map_or((0, 0), EvalCache::stats)
    }

    /// Input rows per position: every symmetry when averaging, else one.
    fn rows_per_position(&self) -> usize {
        match self.options.symmetry {
            SymmetryUse::Average => self.symmetries.len(),
            _ => 1,
        }
    }

    /// Looks every position up in the cache; queues the misses, a row per symmetry they are
    /// evaluated under (a position's rows are consecutive).
    fn take_cached(&mut self, positions: &[G], priors: &mut [f32], values: &mut [f32]) {
        let a = self.net.config().num_actions;
        let rows = self.rows_per_position();
        self.pending.clear();
        for (index, pos) in positions.iter().enumerate() {
            let first = match self.options.symmetry {
                SymmetryUse::Random => self.rng.random_range(0..self.symmetries.len()),
                _ => 0,
            };
            // An averaged entry is keyed as symmetry `len()`, which no single symmetry uses.
            let tag = if rows > 1 { rows } else { first };
            let key = pos.hash() ^ (tag as u64).wrapping_mul(0xa076_1d64_78bd_642f);
            let out = &mut priors[index * a..(index + 1) * a];
            if let Some(cache) = &mut self.cache
                && let Some(v) = cache.get(key, out)
            {
                // The hash may not cover everything legality depends on (Go's superko history),
                // so the cached priors are masked again with this position's moves.
                pos.legal_actions(&mut self.legal);
                remask(out, &self.legal);
                values[index] = v;
                continue;
            }
            self.pending
                .extend((first..first + rows).map(|symmetry| Pending {
                    index,
                    symmetry,
                    key,
                }));
        }
    }

    /// Encodes the queued positions, each under its symmetry, into the input buffer.
    fn encode_pending(&mut self, positions: &[G]) {
        let len = self.scratch.len();
        self.input.resize(self.pending.len() * len, 0.0);
        for (p, dst) in self.pending.iter().zip(self.input.chunks_exact_mut(len)) {
            let pos = &positions[p.index];
            if p.symmetry == 0 {
                pos.encode(dst);
            } else {
                pos.encode(&mut self.scratch);
                self.symmetries[p.symmetry].apply_planes(&self.scratch, dst);
            }
        }
    }
}

impl<G: Game> Evaluator<G> for NetEvaluator<G> {
    fn evaluate(&mut self, positions: &[G], priors: &mut [f32], values: &mut [f32]) {
        let a = self.net.config().num_actions;
        debug_assert!(priors.len() >= positions.len() * a && values.len() >= positions.len());
        self.take_cached(positions, priors, values);
        if self.pending.is_empty() {
            return;
        }
        self.encode_pending(positions);
        let n = self.pending.len();
        let (logits, vals) = self
            .net
            .predict_threads(&self.input, n, self.options.threads);
        let rows = self.rows_per_position();
        let row = |j: usize| &logits[j * a..(j + 1) * a];
        for (g, group) in self.pending.chunks(rows).enumerate() {
            let (first, rest) = (group[0], &group[1..]);
            positions[first.index].legal_actions(&mut self.legal);
            let out = &mut priors[first.index * a..(first.index + 1) * a];
            let j0 = g * rows;
            masked_softmax(row(j0), &self.legal, &self.symmetries[first.symmetry], out);
            let mut value = vals[j0];
            // Averaging: add the other views, then divide (a single view is left untouched).
            for (j, p) in (j0 + 1..).zip(rest) {
                let sym = &self.symmetries[p.symmetry];
                masked_softmax(row(j), &self.legal, sym, &mut self.probs);
                out.iter_mut().zip(&self.probs).for_each(|(o, q)| *o += q);
                value += vals[j];
            }
            if rows > 1 {
                out.iter_mut().for_each(|o| *o /= rows as f32);
                value /= rows as f32;
            }
            values[first.index] = value;
            if let Some(cache) = &mut self.cache {
                cache.insert(first.key, out, value);
            }
        }
    }

    /// The network's ownership and score heads on each position as it stands (no symmetry,
    /// no cache: analysis asks for a few positions at a time).
    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        let len = self.scratch.len();
        self.input.resize(positions.len() * len, 0.0);
        for (pos, dst) in positions.iter().zip(self.input.chunks_exact_mut(len)) {
            pos.encode(dst);
        }
        self.net.auxiliary_heads(&self.input, positions.len())
    }
}

/// Fails unless `net` takes `game`'s encoding and action space.
pub fn check_fits<G: Game>(net: &InferenceNet, game: &G) -> Result<(), NetError> {
    let c = net.config();
    let shape = game.shape();
    if c.input != shape || c.num_actions != game.num_actions() {
        return Err(NetError::Mismatch(format!(
            "network takes {}x{}x{} inputs and {} actions, {} has {}x{}x{} and {}",
            c.input.planes,
            c.input.height,
            c.input.width,
            c.num_actions,
            G::NAME,
            shape.planes,
            shape.height,
            shape.width,
            game.num_actions()
        )));
    }
    Ok(())
}

/// Zeroes `priors` off the `legal` actions and renormalises them if that removed any mass
/// (uniform if nothing is left).
fn remask(priors: &mut [f32], legal: &[Action]) {
    let (mut kept, mut removed) = (0.0, 0.0);
    let mut next = 0;
    for (a, p) in priors.iter_mut().enumerate() {
        if legal.get(next) == Some(&a) {
            next += 1;
            kept += *p;
        } else {
            removed += *p;
            *p = 0.0;
        }
    }
    if removed == 0.0 {
        return;
    }
    if kept > 0.0 && kept.is_finite() {
        priors.iter_mut().for_each(|p| *p /= kept);
    } else {
        let uniform = 1.0 / legal.len().max(1) as f32;
        legal.iter().for_each(|&a| priors[a] = uniform);
    }
}

/// Softmax of `logits` (in the frame of `sym`) over the `legal` actions (in the original frame),
/// written to `out` in the original frame with zeros elsewhere. Falls back to uniform priors if
/// the logits are not finite.
pub fn masked_softmax(logits: &[f32], legal: &[Action], sym: &Symmetry, out: &mut [f32]) {
    out.fill(0.0);
    let max = legal
        .iter()
        .map(|&a| logits[sym.action(a)])
        .fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0.0;
    for &a in legal {
        let e = (logits[sym.action(a)] - max).exp();
        out[a] = e;
        sum += e;
    }
    if sum.is_finite() && sum > 0.0 {
        legal.iter().for_each(|&a| out[a] /= sum);
    } else {
        let uniform = 1.0 / legal.len().max(1) as f32;
        legal.iter().for_each(|&a| out[a] = uniform);
    }
}
