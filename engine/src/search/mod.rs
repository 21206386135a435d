//! Monte Carlo tree search over any [`Game`]: UCT, PUCT and Gumbel AlphaZero in one engine,
//! with virtual-loss batching, tree reuse and an optional MCTS-solver.
//!
//! Three ways to drive it:
//! - [`Search::run`] searches with one evaluator until the budget is spent;
//! - [`Search::gather`] / [`Search::feed`] hand leaves out and take their evaluations back, for a
//!   caller that batches several searches itself;
//! - [`SearchPool`] steps many searches (many self-play games) with one evaluator call per step.
//!
//! Between moves, [`Search::advance`] keeps the subtree of the move played.
//!
//! Values are in [-1, 1]; every public value is from the point of view of the player to move at
//! the root, and Q-values of actions from the point of view of the player choosing them.

mod analysis;
mod batch;
mod config;
mod error;
mod gumbel;
mod noise;
mod result;
mod select;
mod simulate;
mod solver;
mod tree;

#[cfg(test)]
mod tests;
#[cfg(test)]
pub(crate) mod toy;

use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::SmallRng;

use crate::evaluators::Evaluator;
use crate::game::{Action, Game, Player};

pub use analysis::MoveStats;
pub use batch::{Leaves, SearchPool};
pub use config::{Algorithm, Budget, Dirichlet, SearchConfig, defaults};
pub use error::SearchError;
pub use result::SearchResult;
pub use tree::Proof;

use batch::LeafBatch;
use gumbel::GumbelRoot;
use tree::{FLIP, ROOT, SEEN, Tree};

/// A leaf waiting for its evaluation.
#[derive(Clone, Copy, Debug)]
struct Pending {
    /// Arena index of the leaf.
    node: u32,
    /// The player to move at the leaf (the evaluator's point of view).
    player: Player,
    /// Its root-to-leaf path in `Search::paths`.
    path: (u32, u32),
    /// Its legal actions in `Search::legal`.
    legal: (u32, u32),
}

/// Progress of the current search of the root.
#[derive(Clone, Copy, Debug, Default)]
struct Episode {
    started: bool,
    simulations: u32,
    start: Option<Instant>,
}

/// A search tree over `G` with its root position, configuration and scratch buffers.
#[derive(Debug)]
pub struct Search<G: Game> {
    config: SearchConfig,
    root: G,
    /// The player whose point of view the root's statistics are stored in.
    root_mover: Player,
    num_actions: usize,
    tree: Tree,
    rng: SmallRng,
    /// The position of the current descent.
    scratch: G,
    episode: Episode,
    root_noised: bool,
    pending: Vec<Pending>,
    /// Paths of the pending leaves: (node, its mover).
    paths: Vec<(u32, Player)>,
    /// The current descent's path.
    path: Vec<(u32, Player)>,
    /// Legal actions of the pending leaves.
    legal: Vec<Action>,
    legal_buf: Vec<Action>,
    gumbel: GumbelRoot,
    floats: Vec<f32>,
    /// The batch [`Search::run`] evaluates.
    batch: LeafBatch<G>,
}

impl<G: Game> Search<G> {
    /// A search of `root` (which must not be finished) under `config`.
    pub fn new(root: G, config: SearchConfig) -> Result<Search<G>, SearchError> {
        config.validate()?;
        check_root(&root)?;
        let mut search = Search {
            config,
            num_actions: root.num_actions(),
            scratch: root.clone(),
            root,
            root_mover: Player::First,
            tree: Tree::default(),
            rng: SmallRng::seed_from_u64(config.seed),
            episode: Episode::default(),
            root_noised: false,
            pending: Vec::new(),
            paths: Vec::new(),
            path: Vec::new(),
            legal: Vec::new(),
            legal_buf: Vec::new(),
            gumbel: GumbelRoot::default(),
            floats: Vec::new(),
            batch: LeafBatch::default(),
        };
        search.fresh_tree();
        Ok(search)
    }

    /// The configuration.
    pub fn config(&self) -> &SearchConfig {
        &self.config
    }

    /// Replaces the configuration (and reseeds the random numbers); the tree is kept.
    pub fn set_config(&mut self, config: SearchConfig) -> Result<(), SearchError> {
        config.validate()?;
        self.config = config;
        self.rng = SmallRng::seed_from_u64(config.seed);
        Ok(())
    }

    /// The searched position.
    pub fn root(&self) -> &G {
        &self.root
    }

    /// Size of the action space.
    pub fn num_actions(&self) -> usize {
        self.num_actions
    }

    /// Simulations completed by the current search.
    pub fn simulations(&self) -> u32 {
        self.episode.simulations
    }

    /// Nodes in the tree.
    pub fn tree_size(&self) -> usize {
        self.tree.len()
    }

    /// Leaves handed out by [`Search::gather`] and not yet fed back.
    pub fn num_pending(&self) -> usize {
        self.pending.len()
    }

    /// Starts over from `root` with an empty tree (buffers are kept).
    pub fn set_root(&mut self, root: G) -> Result<(), SearchError> {
        check_root(&root)?;
        self.num_actions = root.num_actions();
        self.root = root;
        self.fresh_tree();
        Ok(())
    }

    /// Plays `action` at the root. The subtree below it becomes the tree (compacted, so memory
    /// stays bounded by what is kept); without one the search starts fresh. Leaves waiting for
    /// evaluation are dropped.
    pub fn advance(&mut self, action: Action) -> Result<(), SearchError> {
        if self.root.status().is_over() {
            return Err(SearchError::GameOver);
        }
        if !self.root.is_legal(action) {
            return Err(SearchError::IllegalAction(action));
        }
        let mover = self.root.to_move();
        let child = self.tree.child_with_action(ROOT as usize, action);
        self.root.play(action);
        match child {
            Some(c) if self.tree.node(c).has(SEEN) => {
                self.tree.reroot(c);
                self.root_mover = mover;
                self.reset_episode();
            }
            _ => self.fresh_tree(),
        }
        Ok(())
    }

    /// Begins a new search of the same root, keeping the tree: the next gather or run spends a
    /// whole budget again. Leaves waiting for evaluation are dropped.
    pub fn restart(&mut self) {
        self.cancel_pending();
        self.episode = Episode::default();
    }

    /// Whether the current search has spent its budget (or, with the solver, proven the root).
    pub fn is_done(&self) -> bool {
        self.episode.started && self.pending.is_empty() && self.budget_spent()
    }

    /// Searches until the budget is spent and returns the result. A finished search is
    /// restarted first, so repeated calls each spend a budget.
    pub fn run<E: Evaluator<G> + ?Sized>(
        &mut self,
        evaluator: &mut E,
    ) -> Result<SearchResult, SearchError> {
        self.run_until(evaluator, &mut |_| true)
    }

    /// [`Search::run`], asking `go_on` after each batch whether to go on: `false` ends the search
    /// there, its budget unspent (analysis tools report the tree while it grows and stop it when
    /// their next command arrives).
    pub fn run_until<E: Evaluator<G> + ?Sized>(
        &mut self,
        evaluator: &mut E,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Result<SearchResult, SearchError> {
        self.restart_if_done();
        let mut batch = std::mem::take(&mut self.batch);
        let outcome = self.run_batches(&mut batch, evaluator, go_on);
        self.batch = batch;
        outcome?;
        self.result()
    }

    fn run_batches<E: Evaluator<G> + ?Sized>(
        &mut self,
        batch: &mut LeafBatch<G>,
        evaluator: &mut E,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Result<(), SearchError> {
        loop {
            batch.leaves.clear();
            if self.gather(self.config.leaves_per_batch, &mut batch.leaves)? == 0 {
                return Ok(());
            }
            batch.evaluate(evaluator, self.num_actions);
            self.feed(&batch.priors, &batch.values)?;
            if !go_on(self) {
                return Ok(());
            }
        }
    }

    /// Restarts a search that has finished.
    pub(crate) fn restart_if_done(&mut self) {
        if self.is_done() {
            self.episode = Episode::default();
        }
    }

    fn fresh_tree(&mut self) {
        self.tree.reset();
        self.root_mover = self.root.to_move().other();
        let flip = if self.root.to_move() != self.root_mover {
            FLIP
        } else {
            0
        };
        self.tree.node_mut(ROOT as usize).flags = SEEN | flip;
        self.root_noised = false;
        self.reset_episode();
    }

    fn reset_episode(&mut self) {
        self.pending.clear();
        self.paths.clear();
        self.legal.clear();
        self.episode = Episode::default();
        self.root_noised = false;
    }

    /// Starts the current search if it has not started: checks the root, starts the clock and
    /// prepares an already expanded root.
    fn begin(&mut self) -> Result<(), SearchError> {
        if self.episode.started {
            return Ok(());
        }
        check_root(&self.root)?;
        self.episode = Episode {
            started: true,
            simulations: 0,
            start: Some(Instant::now()),
        };
        if self.tree.root().is_expanded() {
            self.prepare_root();
        }
        Ok(())
    }

    /// Root noise for this search: Dirichlet on the priors, or the Gumbel root's state.
    fn prepare_root(&mut self) {
        match self.config.algorithm {
            Algorithm::Gumbel { considered, .. } => {
                let sample = self.config.root_noise;
                self.gumbel
                    .begin(&self.tree, &mut self.rng, sample, considered);
            }
            _ if self.config.root_noise && !self.root_noised => {
                let children = self.tree.children_mut(ROOT as usize);
                noise::add_dirichlet(
                    children,
                    &self.config.dirichlet,
                    &mut self.rng,
                    &mut self.floats,
                );
                self.root_noised = true;
            }
            _ => {}
        }
    }

    /// Whether no further descent may start: budget or time spent, or the root proven.
    fn budget_spent(&self) -> bool {
        let root = self.tree.root();
        if !root.is_expanded() {
            return false;
        }
        let started = self.episode.simulations as usize + self.pending.len();
        root.proof.is_some()
            || started >= self.config.budget.simulations as usize
            || self
                .config
                .budget
                .time
                .is_some_and(|limit| self.episode.start.is_some_and(|t| t.elapsed() >= limit))
    }
}

fn check_root<G: Game>(root: &G) -> Result<(), SearchError> {
    if root.num_actions() > 1 << 16 {
        return Err(SearchError::ActionSpaceTooLarge(root.num_actions()));
    }
    if root.status().is_over() {
        return Err(SearchError::GameOver);
    }
    Ok(())
}
