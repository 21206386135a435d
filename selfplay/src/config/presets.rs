//! Per-game starting configurations, sized for the project's 2-core CPU machine.
//!
//! These are first guesses, not tuned results. The reasoning behind the main numbers:
//! - Dirichlet alpha ~ 10 / (typical number of legal moves), as AlphaZero scaled it per game.
//! - Temperature 1 for roughly the opening quarter of a typical game, then greedy moves.
//! - Playout-cap randomization (KataGo) on the longer games: a quarter of the moves get a full
//!   search and become samples, the rest a quarter of the simulations; off for tic-tac-toe,
//!   whose games are too short to need it.
//! - The replay window starts at about ten iterations of samples and grows by about half an
//!   iteration's worth per iteration, so the data's age in iterations grows slowly.
//! - AdamW at 1e-3: forgiving with tiny networks and little tuning.
//! - Every sample is trained on about 4 times (across symmetries) on average.

use rzero_engine::network::{
    DEFAULT_OWNERSHIP_WEIGHT, DEFAULT_SCORE_WEIGHT, DeviceChoice, NetSize,
};
use rzero_engine::search::defaults;

use super::sections::*;
use super::{Config, GameKind};

/// The preset for `game`; `size` only matters for Go (default 9). An unsupported size is kept
/// as given so that validation can name it.
pub(super) fn preset(game: GameKind, size: Option<usize>) -> Config {
    match game {
        GameKind::TicTacToe => tictactoe(size.unwrap_or(3)),
        GameKind::Connect4 => connect4(size.unwrap_or(7)),
        GameKind::Go => go(size.unwrap_or(9)),
    }
}

/// What all presets share; the game functions change what differs.
fn base(name: GameKind, size: usize) -> Config {
    Config {
        game: GameSection {
            name,
            size,
            komi: 0.0,
            inputs: Default::default(),
        },
        run: RunSection {
            iterations: 100,
            hours: 0.0,
            seed: 1,
            device: DeviceChoice::Cpu,
        },
        search: SearchSection {
            kind: SearchKind::Puct,
            simulations: 200,
            cheap_simulations: 50,
            full_search_fraction: 0.25,
            c_puct: f64::from(defaults::C_PUCT),
            fpu_reduction: f64::from(defaults::FPU_REDUCTION),
            dirichlet_alpha: 1.0,
            dirichlet_weight: f64::from(defaults::DIRICHLET_WEIGHT),
            temperature_plies: 10,
            random_opening_plies: 0,
            fork_fraction: 0.0,
            gumbel_m: defaults::GUMBEL_CONSIDERED,
            gumbel_c_visit: f64::from(defaults::GUMBEL_C_VISIT),
            gumbel_c_scale: f64::from(defaults::GUMBEL_C_SCALE),
            leaves_per_batch: 8,
            virtual_loss: f64::from(defaults::VIRTUAL_LOSS),
            solver: false,
        },
        network: NetSize::default_for(name.name()),
        replay: ReplaySection {
            window_min: 10_000,
            window_max: 100_000,
            window_growth: 500,
            symmetries: true,
        },
        training: TrainingSection {
            batch_size: 128,
            learning_rate: 0.001,
            lr_schedule: LrSchedule::Step,
            lr_decay_iterations: 100,
            lr_decay_factor: 0.3,
            optimizer: Optimizer::Adamw,
            momentum: 0.9,
            weight_decay: 0.0001,
            train_ratio: 4.0,
            value_target_mix: 0.25,
            checkpoint_every: 5,
            ownership_weight: DEFAULT_OWNERSHIP_WEIGHT,
            score_weight: DEFAULT_SCORE_WEIGHT,
        },
        selfplay: SelfPlaySection {
            games_per_iteration: 100,
            parallel_games: 32,
            threads: 2,
            overlap_training: false,
        },
        evaluation: EvaluationSection {
            every: 5,
            games: 40,
            gating: false,
            gating_threshold: 0.55,
            uct_simulations: 1000,
            solver_positions: true,
        },
    }
}

/// Tic-tac-toe: a small network, every search full, about 1,500 samples per iteration. Moves
/// are drawn from the visits for the first 4 plies with strong root noise, so that the games
/// reach positions a good player never allows (the optimal-move share is measured on all of
/// them); values mix in the root value because such games are noisy. What 100 iterations reach,
/// and how long they take: docs/performance.md ("Figures behind the defaults").
fn tictactoe(size: usize) -> Config {
    let mut c = base(GameKind::TicTacToe, size);
    c.run.iterations = 100;
    c.search = SearchSection {
        simulations: 128,
        cheap_simulations: 128,
        full_search_fraction: 1.0,
        temperature_plies: 4,
        dirichlet_weight: 0.5,
        gumbel_m: 8,
        leaves_per_batch: 4,
        ..c.search
    };
    c.replay = ReplaySection {
        window_min: 4_000,
        window_max: 20_000,
        window_growth: 500,
        ..c.replay
    };
    c.training = TrainingSection {
        batch_size: 64,
        learning_rate: 0.002,
        lr_schedule: LrSchedule::Cosine,
        lr_decay_iterations: 100,
        lr_decay_factor: 0.1,
        value_target_mix: 0.3,
        ..c.training
    };
    c.selfplay.games_per_iteration = 200;
    c.evaluation.uct_simulations = 200;
    c
}

/// Connect-four: the base (7 legal moves, ~36-ply games, ~900 samples per iteration).
fn connect4(size: usize) -> Config {
    let mut c = base(GameKind::Connect4, size);
    c.run.iterations = 200;
    c.search.gumbel_m = 7;
    c
}

/// Go: two tiers (up to 6x6, and larger), with alpha and the temperature plies following the
/// board area.
fn go(size: usize) -> Config {
    let mut c = base(GameKind::Go, size);
    let cells = size.saturating_mul(size);
    let large = size >= 7;
    c.game.komi = 7.5;
    c.run.iterations = 200;
    c.search.simulations = if large { 200 } else { 100 };
    c.search.cheap_simulations = c.search.simulations / 4;
    // About half the points are legal in a typical position: alpha = 10 / (cells / 2).
    let alpha = 20.0 / cells.max(1) as f64;
    c.search.dirichlet_alpha = (alpha.clamp(0.03, 1.0) * 100.0).round() / 100.0;
    c.search.temperature_plies = cells / 4;
    // The small boards keep the connect-four tower; 7x7 and up get the engine's Go size.
    c.network = NetSize::default_for(if large { "go" } else { "connect4" });
    if large {
        c.replay.window_min = 20_000;
        c.replay.window_max = 200_000;
        c.replay.window_growth = 1_000;
        c.training.batch_size = 256;
        c.selfplay.games_per_iteration = 50;
        c.evaluation.uct_simulations = 2000;
    }
    c.training.checkpoint_every = 2;
    c.evaluation.games = 20;
    c.evaluation.solver_positions = false;
    c
}
