//! The sections of a run's TOML configuration, one struct per `[section]`.
//!
//! Every struct denies unknown fields so a misspelt key is an error, not a silent default.
//! Floats are `f64` so the written TOML shows the values as typed (`0.3`, not `0.30000001`).

use rzero_engine::network::DeviceChoice;
use rzero_games::GameKind;
use rzero_games::go::GoInputs;
use serde::{Deserialize, Serialize};

/// `[game]`: which game and variant.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GameSection {
    /// `tictactoe`, `connect4` or `go`.
    pub name: GameKind,
    /// Board side. Go: 2..=19 (presets tuned for 5..=9); tic-tac-toe is always 3 and
    /// connect-four always 7 (its number of columns).
    pub size: usize,
    /// Points given to White (Go only; must stay 0 for the other games).
    pub komi: f64,
    /// `[game.inputs]`: Go's extra network inputs and self-play's komi spread (Go only; see
    /// `rzero_games::go::GoInputs` for each key). Absent means none.
    #[serde(default, skip_serializing_if = "GoInputs::is_plain")]
    pub inputs: GoInputs,
}

/// `[run]`: how long the run goes, its randomness, and where its network runs.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSection {
    /// Stop after this many iterations in total; 0 means no limit.
    pub iterations: u64,
    /// Wall-time limit in hours, in total: no iteration starts that would end past it if it took
    /// as long as the slowest of the run's last 10 (or `evaluation.every`, if more); 0: no limit.
    pub hours: f64,
    /// Seed of every random stream of the run (self-play, sampling, evaluation).
    pub seed: u64,
    /// Where the network trains and evaluates self-play's positions (the searches stay on the
    /// CPU threads): `cpu`, `wgpu`, `vulkan`, `cuda[:N]` or `rocm[:N]`, a GPU only in a binary
    /// built with its feature. Like `selfplay.threads` it may change on resume and is not part
    /// of the run's hash; `cpu` is not written out.
    #[serde(default, skip_serializing_if = "is_cpu")]
    pub device: DeviceChoice,
}

fn is_cpu(device: &DeviceChoice) -> bool {
    *device == DeviceChoice::Cpu
}

/// Which root search self-play uses.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SearchKind {
    /// AlphaZero's PUCT with Dirichlet noise at the root.
    Puct,
    /// Gumbel AlphaZero: sequential halving over `gumbel_m` sampled actions at the root.
    Gumbel,
}

/// `[search]`: the tree search run at every self-play move.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSection {
    /// `puct` or `gumbel`.
    pub kind: SearchKind,
    /// Simulations of a full search (its position becomes a training sample).
    pub simulations: usize,
    /// Simulations of a cheap search (KataGo's playout-cap randomization: played, not recorded).
    pub cheap_simulations: usize,
    /// Share of moves searched fully, in (0, 1]; 1 turns playout-cap randomization off.
    pub full_search_fraction: f64,
    /// Exploration constant of PUCT.
    pub c_puct: f64,
    /// First-play urgency: an unvisited child is valued at the parent's value minus this.
    pub fpu_reduction: f64,
    /// Concentration of the Dirichlet noise added to the root priors (PUCT only).
    pub dirichlet_alpha: f64,
    /// Weight of that noise in the root priors, in [0, 1].
    pub dirichlet_weight: f64,
    /// Plies played with temperature 1 (moves drawn in proportion to visits); then temperature 0.
    pub temperature_plies: usize,
    /// Each self-play game starts after a uniformly drawn 0..=N uniformly random plies (not
    /// recorded), so the network also sees positions its own play avoids; 0 turns this off.
    #[serde(default)]
    pub random_opening_plies: usize,
    /// Share of self-play games, in [0, 1), that start from a position of an earlier game with
    /// a different, uniformly random move played there (KataGo's side branches); 0: none.
    #[serde(default)]
    pub fork_fraction: f64,
    /// Actions sampled at the root by Gumbel search.
    pub gumbel_m: usize,
    /// Gumbel `c_visit` of the completed-Q transform.
    pub gumbel_c_visit: f64,
    /// Gumbel `c_scale` of the completed-Q transform.
    pub gumbel_c_scale: f64,
    /// Leaves collected (with virtual loss) before one batched network call.
    pub leaves_per_batch: usize,
    /// Virtual loss added to a path while its leaf waits for evaluation.
    pub virtual_loss: f64,
    /// MCTS-solver in self-play: proven wins, losses and draws back up exactly, so the root
    /// values and Q-values that become targets are exact near the end of a game.
    #[serde(default)]
    pub solver: bool,
}

/// `[replay]`: the window of recent samples that training draws from.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplaySection {
    /// Window size (samples) at iteration 0.
    pub window_min: usize,
    /// Largest window size (samples), which bounds memory.
    pub window_max: usize,
    /// Samples the window grows by per iteration, from `window_min` up to `window_max`.
    pub window_growth: usize,
    /// Apply a random board symmetry to every sampled training position.
    pub symmetries: bool,
}

impl ReplaySection {
    /// The window size in force during `iteration` (0-based), growing linearly to the cap.
    pub fn window_size(&self, iteration: u64) -> usize {
        let grown = (self.window_growth as u64).saturating_mul(iteration);
        let size = (self.window_min as u64).saturating_add(grown);
        size.min(self.window_max as u64) as usize
    }
}

/// How the learning rate changes over iterations.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LrSchedule {
    /// Always `learning_rate`.
    Constant,
    /// Multiplied by `lr_decay_factor` every `lr_decay_iterations`.
    Step,
    /// Cosine from `learning_rate` down to `learning_rate * lr_decay_factor` over
    /// `lr_decay_iterations`, then flat; with `lr_decay_iterations = 0`, over the run's budget
    /// (`[run] iterations` or `hours`), so the decay ends with the run on any machine.
    Cosine,
}

/// The optimizer.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Optimizer {
    /// Stochastic gradient descent with momentum (AlphaZero's choice).
    Sgd,
    /// Adam with decoupled weight decay.
    Adamw,
}

/// `[training]`: how the network learns from the replay window.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingSection {
    /// Samples per gradient step.
    pub batch_size: usize,
    /// Learning rate at iteration 0.
    pub learning_rate: f64,
    /// `constant`, `step` or `cosine`.
    pub lr_schedule: LrSchedule,
    /// Iterations per step (`step`) or of the whole decay (`cosine`; 0: the whole budget).
    pub lr_decay_iterations: u64,
    /// Factor per step (`step`) or final factor (`cosine`), in (0, 1].
    pub lr_decay_factor: f64,
    /// `sgd` or `adamw`.
    pub optimizer: Optimizer,
    /// Momentum (SGD only), in [0, 1).
    pub momentum: f64,
    /// L2 (SGD) or decoupled (AdamW) weight decay.
    pub weight_decay: f64,
    /// Samples trained per sample generated: gradient steps per iteration are
    /// `ceil(train_ratio * new_samples / batch_size)`.
    pub train_ratio: f64,
    /// Value target = `(1 - mix) * z + mix * root_value`, in [0, 1]; 0 trains on outcomes only.
    pub value_target_mix: f64,
    /// Keep a checkpoint every this many iterations (the run resumes from the latest one).
    pub checkpoint_every: u64,
    /// Weight of the ownership head's loss (`network.ownership`), >= 0.
    #[serde(default = "default_ownership_weight")]
    pub ownership_weight: f64,
    /// Weight of the score head's loss (`network.score`), >= 0.
    #[serde(default = "default_score_weight")]
    pub score_weight: f64,
}

fn default_ownership_weight() -> f64 {
    rzero_engine::network::DEFAULT_OWNERSHIP_WEIGHT
}

fn default_score_weight() -> f64 {
    rzero_engine::network::DEFAULT_SCORE_WEIGHT
}

impl TrainingSection {
    /// The learning rate during `iteration` (0-based), started with `budget_share` of the run's
    /// budget spent (in [0, 1]; only a cosine over the budget reads it).
    pub fn learning_rate_at(&self, iteration: u64, budget_share: f64) -> f64 {
        let span = self.lr_decay_iterations.max(1);
        match self.lr_schedule {
            LrSchedule::Constant => self.learning_rate,
            LrSchedule::Step => {
                let steps = (iteration / span).min(i32::MAX as u64) as i32;
                self.learning_rate * self.lr_decay_factor.powi(steps)
            }
            LrSchedule::Cosine => {
                let t = match self.lr_decay_iterations {
                    0 => budget_share.clamp(0.0, 1.0),
                    _ => (iteration.min(span) as f64) / span as f64,
                };
                let factor = self.lr_decay_factor
                    + (1.0 - self.lr_decay_factor) * 0.5 * (1.0 + (std::f64::consts::PI * t).cos());
                self.learning_rate * factor
            }
        }
    }

    /// Gradient steps for an iteration that generated `new_samples`.
    pub fn steps_for(&self, new_samples: usize) -> usize {
        (self.train_ratio * new_samples as f64 / self.batch_size as f64).ceil() as usize
    }

    /// The value target of a sample with outcome `z` and search root value `root_value`.
    pub fn value_target(&self, z: f32, root_value: f32) -> f32 {
        let mix = self.value_target_mix as f32;
        (1.0 - mix) * z + mix * root_value
    }

    /// Whether a checkpoint is kept after finishing `iteration` (0-based).
    pub fn is_checkpoint(&self, iteration: u64) -> bool {
        (iteration + 1).is_multiple_of(self.checkpoint_every.max(1))
    }
}

/// `[selfplay]`: how games are generated.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelfPlaySection {
    /// Games played per iteration.
    pub games_per_iteration: usize,
    /// Games in flight at once (their leaves share network batches).
    pub parallel_games: usize,
    /// Worker threads.
    pub threads: usize,
    /// Train while the games are played instead of after them, on a thread of its own, so no
    /// core idles during training. Self-play then uses a network one iteration older: iteration
    /// i trains on the samples up to i - 1 (as many steps as i - 1's samples ask for), and its
    /// own games join the window afterwards.
    #[serde(default)]
    pub overlap_training: bool,
}

/// `[evaluation]`: how strength is measured.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSection {
    /// Evaluate after every this many iterations.
    pub every: u64,
    /// Games against the previous checkpoint, and against the UCT reference.
    pub games: usize,
    /// Keep a new network only if it scores at least `gating_threshold` against the previous one.
    pub gating: bool,
    /// Score (wins + draws / 2, per game) needed to pass gating, in (0, 1].
    pub gating_threshold: f64,
    /// Simulations per move of the UCT (random rollout) reference player; 0 skips it.
    pub uct_simulations: usize,
    /// Measure the share of optimal moves on solved positions (tic-tac-toe, connect-four).
    pub solver_positions: bool,
}

impl EvaluationSection {
    /// Whether to evaluate after finishing `iteration` (0-based).
    pub fn is_due(&self, iteration: u64) -> bool {
        (iteration + 1).is_multiple_of(self.every.max(1))
    }
}
