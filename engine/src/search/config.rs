//! Search settings: the selection rule, the budget, root noise, batching and the solver.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::SearchError;

/// The default of every search constant, declared once: the engine's constructors below,
/// self-play's presets and the docs read them.
pub mod defaults {
    /// UCT's exploration constant.
    pub const UCT_C: f32 = 2.0;
    /// PUCT's exploration constant.
    pub const C_PUCT: f32 = 1.5;
    /// PUCT's first-play urgency reduction.
    pub const FPU_REDUCTION: f32 = 0.25;
    /// Gumbel's actions considered at the root.
    pub const GUMBEL_CONSIDERED: usize = 16;
    /// Gumbel's `c_visit`.
    pub const GUMBEL_C_VISIT: f32 = 50.0;
    /// Gumbel's `c_scale`.
    pub const GUMBEL_C_SCALE: f32 = 1.0;
    /// The share of Dirichlet noise in the root priors.
    pub const DIRICHLET_WEIGHT: f32 = 0.25;
    /// Virtual loss per pending visit.
    pub const VIRTUAL_LOSS: f32 = 1.0;
}

/// How children are selected (and, for Gumbel, how the root is searched).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Algorithm {
    /// UCB1 on the mean value: `Q + c * sqrt(ln N / n)`, unvisited children first.
    Uct {
        /// Exploration constant `c`.
        c: f32,
    },
    /// AlphaZero's PUCT: `Q + c_puct * P * sqrt(N) / (1 + n)`, with first-play urgency
    /// `FPU = Q(parent) - fpu_reduction * sqrt(sum of the priors of visited children)`
    /// as the value of unvisited children (Leela Zero, KataGo).
    Puct {
        /// Exploration constant `c_puct`.
        c_puct: f32,
        /// How much worse than the parent an unvisited child is assumed to be.
        fpu_reduction: f32,
    },
    /// Gumbel AlphaZero (Danihelka et al. 2022): Gumbel-top-k sampling of root candidates,
    /// sequential halving over the budget, deterministic interior selection on completed Q-values.
    Gumbel {
        /// Root candidates `m` (fewer when fewer moves are legal).
        considered: usize,
        /// `c_visit` of `sigma(q) = (c_visit + max visits) * c_scale * q`.
        c_visit: f32,
        /// `c_scale` of the same transform.
        c_scale: f32,
    },
}

impl Algorithm {
    /// UCT with exploration constant 2 (OpenSpiel's default for value range [-1, 1]).
    pub const UCT: Algorithm = Algorithm::Uct { c: defaults::UCT_C };
    /// PUCT with `c_puct = 1.5` and Leela Zero's FPU reduction 0.25.
    pub const PUCT: Algorithm = Algorithm::Puct {
        c_puct: defaults::C_PUCT,
        fpu_reduction: defaults::FPU_REDUCTION,
    };
    /// Gumbel with the paper's defaults: 16 candidates, `c_visit = 50`, `c_scale = 1`.
    pub const GUMBEL: Algorithm = Algorithm::Gumbel {
        considered: defaults::GUMBEL_CONSIDERED,
        c_visit: defaults::GUMBEL_C_VISIT,
        c_scale: defaults::GUMBEL_C_SCALE,
    };
}

/// How long one search runs: at most `simulations`, and at most `time` when given.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    /// Simulations (leaf evaluations or exact terminal back-ups) per search.
    pub simulations: u32,
    /// Wall-clock limit per search.
    pub time: Option<Duration>,
}

impl Budget {
    /// A fixed number of simulations.
    pub fn simulations(simulations: u32) -> Budget {
        Budget {
            simulations,
            time: None,
        }
    }

    /// A wall-clock limit (no simulation limit). Gumbel search plans its sequential halving for
    /// `u32::MAX` simulations then, so give it a simulation count too.
    pub fn time(time: Duration) -> Budget {
        Budget {
            simulations: u32::MAX,
            time: Some(time),
        }
    }
}

/// Dirichlet noise mixed into the root priors for self-play exploration (UCT and PUCT).
///
/// The concentration per move is `alpha = clamp(total_alpha / legal moves, min_alpha, max_alpha)`,
/// so the noise keeps the same overall shape whatever the branching factor: `total_alpha = 10`
/// gives AlphaZero's 0.03 on a 19x19 board (361 moves), 0.12 on 9x9 Go and the clip 1.0 for
/// tic-tac-toe and connect-four.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dirichlet {
    /// Sum of the concentrations before clipping.
    pub total_alpha: f32,
    /// Lower clip of the per-move concentration.
    pub min_alpha: f32,
    /// Upper clip of the per-move concentration.
    pub max_alpha: f32,
    /// Weight of the noise: `P = (1 - weight) * P + weight * noise`.
    pub weight: f32,
}

impl Default for Dirichlet {
    fn default() -> Self {
        Dirichlet {
            total_alpha: 10.0,
            min_alpha: 0.03,
            max_alpha: 1.0,
            weight: defaults::DIRICHLET_WEIGHT,
        }
    }
}

impl Dirichlet {
    /// The per-move concentration for `legal` moves.
    pub fn alpha(&self, legal: usize) -> f32 {
        (self.total_alpha / legal.max(1) as f32).clamp(self.min_alpha, self.max_alpha)
    }
}

/// Everything that configures one search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchConfig {
    /// The selection rule.
    pub algorithm: Algorithm,
    /// Simulations and time per search.
    pub budget: Budget,
    /// Leaves gathered (under virtual loss) per evaluator call.
    pub leaves_per_batch: usize,
    /// Value each in-flight visit counts as a loss for, while its leaf waits for evaluation.
    pub virtual_loss: f32,
    /// Self-play exploration at the root: Dirichlet noise for UCT/PUCT, sampled Gumbel noise
    /// for Gumbel (off: Gumbel takes the top candidates by prior, deterministically).
    pub root_noise: bool,
    /// The Dirichlet noise used when `root_noise` is on.
    pub dirichlet: Dirichlet,
    /// Move choice from the visit counts: 0 plays the most visited move, `t > 0` samples in
    /// proportion to `visits^(1/t)`. Gumbel search ignores it (its choice is the halving winner).
    pub temperature: f32,
    /// MCTS-solver: propagate proven wins, losses and draws up the tree.
    pub solver: bool,
    /// Seed of the search's random numbers (noise and temperature sampling).
    pub seed: u64,
}

impl SearchConfig {
    /// A configuration of `algorithm` with `simulations` per search and the other settings at
    /// their evaluation defaults: one leaf per call, no noise, temperature 0, no solver, seed 0.
    pub fn new(algorithm: Algorithm, simulations: u32) -> SearchConfig {
        SearchConfig {
            algorithm,
            budget: Budget::simulations(simulations),
            leaves_per_batch: 1,
            virtual_loss: defaults::VIRTUAL_LOSS,
            root_noise: false,
            dirichlet: Dirichlet::default(),
            temperature: 0.0,
            solver: false,
            seed: 0,
        }
    }

    /// UCT (c = 2) with `simulations` per search; pair it with a rollout evaluator.
    pub fn uct(simulations: u32) -> SearchConfig {
        SearchConfig::new(Algorithm::UCT, simulations)
    }

    /// PUCT with its defaults and `simulations` per search.
    pub fn puct(simulations: u32) -> SearchConfig {
        SearchConfig::new(Algorithm::PUCT, simulations)
    }

    /// Gumbel with the paper's defaults and `simulations` per search.
    pub fn gumbel(simulations: u32) -> SearchConfig {
        SearchConfig::new(Algorithm::GUMBEL, simulations)
    }

    /// Checks every setting; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SearchError> {
        if self.budget.simulations == 0 || self.budget.time == Some(Duration::ZERO) {
            return Err(SearchError::ZeroBudget);
        }
        let bad = |what: &str| Err(SearchError::InvalidConfig(what.to_string()));
        let nonneg = |x: f32| x.is_finite() && x >= 0.0;
        match self.algorithm {
            Algorithm::Uct { c } if !nonneg(c) => return bad("UCT c must be finite and >= 0"),
            Algorithm::Puct { c_puct, .. } if !nonneg(c_puct) => {
                return bad("c_puct must be finite and >= 0");
            }
            Algorithm::Puct { fpu_reduction, .. } if !fpu_reduction.is_finite() => {
                return bad("fpu_reduction must be finite");
            }
            Algorithm::Gumbel { considered: 0, .. } => {
                return bad("Gumbel needs at least one considered action");
            }
            Algorithm::Gumbel {
                c_visit, c_scale, ..
            } if !nonneg(c_visit) || !nonneg(c_scale) => {
                return bad("c_visit and c_scale must be finite and >= 0");
            }
            _ => {}
        }
        if self.leaves_per_batch == 0 {
            return bad("leaves_per_batch must be at least 1");
        }
        if !nonneg(self.virtual_loss) {
            return bad("virtual_loss must be finite and >= 0");
        }
        if !nonneg(self.temperature) {
            return bad("temperature must be finite and >= 0");
        }
        let d = self.dirichlet;
        let alphas_ok = d.min_alpha > 0.0
            && d.min_alpha <= d.max_alpha
            && d.max_alpha.is_finite()
            && d.total_alpha > 0.0
            && d.total_alpha.is_finite();
        if !alphas_ok || !(0.0..=1.0).contains(&d.weight) {
            return bad("Dirichlet alphas must be positive and ordered, its weight in [0, 1]");
        }
        Ok(())
    }
}

impl Default for SearchConfig {
    /// PUCT with 800 simulations (AlphaZero's self-play budget).
    fn default() -> Self {
        SearchConfig::puct(800)
    }
}
