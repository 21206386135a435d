//! Leaf batches, and a pool that steps many searches with one evaluator call per step.
//!
//! Self-play runs many games at once: each game's [`Search`] gathers a few leaves under virtual
//! loss, the pool concatenates them into one batch for the network, and feeds every search its
//! slice of the answer.

use std::borrow::BorrowMut;

use crate::evaluators::Evaluator;
use crate::game::Game;

use super::{Search, SearchError};

/// A reusable list of positions awaiting evaluation. Slots are overwritten with `clone_from`,
/// so gathering allocates nothing once the buffer has grown.
#[derive(Debug)]
pub struct Leaves<G> {
    states: Vec<G>,
    len: usize,
}

impl<G> Default for Leaves<G> {
    fn default() -> Self {
        Leaves {
            states: Vec::new(),
            len: 0,
        }
    }
}

impl<G: Game> Leaves<G> {
    /// An empty list.
    pub fn new() -> Self {
        Leaves::default()
    }

    /// Positions held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no position is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Forgets the positions (keeping their buffers for reuse).
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The positions, in gathering order.
    pub fn as_slice(&self) -> &[G] {
        &self.states[..self.len]
    }

    /// Appends a copy of `state`.
    pub(crate) fn push(&mut self, state: &G) {
        if self.len < self.states.len() {
            self.states[self.len].clone_from(state);
        } else {
            self.states.push(state.clone());
        }
        self.len += 1;
    }
}

/// Leaves with room for the evaluator's answers.
#[derive(Debug)]
pub(crate) struct LeafBatch<G> {
    pub leaves: Leaves<G>,
    pub priors: Vec<f32>,
    pub values: Vec<f32>,
}

impl<G> Default for LeafBatch<G> {
    fn default() -> Self {
        LeafBatch {
            leaves: Leaves::default(),
            priors: Vec::new(),
            values: Vec::new(),
        }
    }
}

impl<G: Game> LeafBatch<G> {
    /// Runs the evaluator on all the leaves (nothing when there are none).
    pub fn evaluate<E: Evaluator<G> + ?Sized>(&mut self, evaluator: &mut E, num_actions: usize) {
        let n = self.leaves.len();
        self.priors.clear();
        self.priors.resize(n * num_actions, 0.0);
        self.values.clear();
        self.values.resize(n, 0.0);
        if n > 0 {
            evaluator.evaluate(self.leaves.as_slice(), &mut self.priors, &mut self.values);
        }
    }
}

/// Steps several searches together, pooling their leaves into one evaluator call per step.
///
/// The searches may have different configurations but must all be over the same game
/// configuration (one action-space size). Each gathers up to its own `leaves_per_batch`.
#[derive(Debug)]
pub struct SearchPool<G> {
    batch: LeafBatch<G>,
    /// (search index, first leaf, leaf count) of every search that gathered this step.
    spans: Vec<(usize, usize, usize)>,
}

impl<G> Default for SearchPool<G> {
    fn default() -> Self {
        SearchPool {
            batch: LeafBatch::default(),
            spans: Vec::new(),
        }
    }
}

impl<G: Game> SearchPool<G> {
    /// An empty pool (its buffers grow on first use).
    pub fn new() -> Self {
        SearchPool::default()
    }

    /// One step: every unfinished search gathers leaves, the evaluator sees all of them in one
    /// call, and each search is fed its share. Returns the number of leaves evaluated: 0 once
    /// every search is done. On an error no search is left with leaves waiting.
    pub fn step<S, E>(
        &mut self,
        searches: &mut [S],
        evaluator: &mut E,
    ) -> Result<usize, SearchError>
    where
        S: BorrowMut<Search<G>>,
        E: Evaluator<G> + ?Sized,
    {
        self.batch.leaves.clear();
        self.spans.clear();
        let mut num_actions = 0;
        for (i, search) in searches.iter_mut().enumerate() {
            let search = search.borrow_mut();
            let start = self.batch.leaves.len();
            let max = search.config().leaves_per_batch;
            let gathered = search
                .gather(max, &mut self.batch.leaves)
                .and_then(|count| {
                    if count > 0 && num_actions != 0 && search.num_actions() != num_actions {
                        search.cancel_pending();
                        let why = "pooled searches must share one action space";
                        return Err(SearchError::InvalidConfig(why.into()));
                    }
                    Ok(count)
                });
            match gathered {
                Ok(0) => {}
                Ok(count) => {
                    num_actions = search.num_actions();
                    self.spans.push((i, start, count));
                }
                Err(error) => {
                    self.cancel(searches);
                    return Err(error);
                }
            }
        }
        self.batch.evaluate(evaluator, num_actions);
        for &(i, start, count) in &self.spans {
            let priors = &self.batch.priors[start * num_actions..(start + count) * num_actions];
            let values = &self.batch.values[start..start + count];
            searches[i].borrow_mut().feed(priors, values)?;
        }
        Ok(self.batch.leaves.len())
    }

    /// Steps until every search has finished its budget.
    pub fn run<S, E>(&mut self, searches: &mut [S], evaluator: &mut E) -> Result<(), SearchError>
    where
        S: BorrowMut<Search<G>>,
        E: Evaluator<G> + ?Sized,
    {
        for search in searches.iter_mut() {
            search.borrow_mut().restart_if_done();
        }
        while self.step(searches, evaluator)? > 0 {}
        Ok(())
    }

    fn cancel<S: BorrowMut<Search<G>>>(&self, searches: &mut [S]) {
        for &(i, _, _) in &self.spans {
            searches[i].borrow_mut().cancel_pending();
        }
    }
}
