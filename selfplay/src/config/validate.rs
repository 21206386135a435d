//! The rules every configuration value must follow, each failure naming its dotted key.

use rzero_engine::network::NetSize;
use std::fmt;

use rzero_games::go::{GoInputs, MAX_SIZE, MIN_SIZE};

use super::sections::*;
use super::{Config, GameKind};

/// A value that breaks a rule.
#[derive(Clone, PartialEq, Debug)]
pub struct Invalid {
    /// Dotted key, e.g. `search.c_puct`.
    pub key: &'static str,
    /// The value as given.
    pub value: String,
    /// The rule it breaks.
    pub rule: String,
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.rule)
    }
}

/// Checks the whole configuration, stopping at the first broken rule.
pub fn validate(c: &Config) -> Result<(), Invalid> {
    game(&c.game)?;
    run(&c.run)?;
    search(&c.search)?;
    network(&c.network, c.game.name)?;
    replay(&c.replay)?;
    training(&c.training, &c.run)?;
    selfplay(&c.selfplay)?;
    evaluation(&c.evaluation, c.game.name)
}

fn rule(ok: bool, key: &'static str, value: impl fmt::Display, rule: &str) -> Result<(), Invalid> {
    if ok {
        Ok(())
    } else {
        Err(Invalid {
            key,
            value: value.to_string(),
            rule: rule.to_owned(),
        })
    }
}

fn at_least<T: PartialOrd + fmt::Display>(key: &'static str, v: T, min: T) -> Result<(), Invalid> {
    let text = format!("must be at least {min}");
    rule(v >= min, key, v, &text)
}

fn positive(key: &'static str, v: f64) -> Result<(), Invalid> {
    rule(
        v.is_finite() && v > 0.0,
        key,
        v,
        "must be a positive number",
    )
}

fn non_negative(key: &'static str, v: f64) -> Result<(), Invalid> {
    rule(v.is_finite() && v >= 0.0, key, v, "must be a number >= 0")
}

fn unit(key: &'static str, v: f64) -> Result<(), Invalid> {
    rule((0.0..=1.0).contains(&v), key, v, "must be in [0, 1]")
}

fn game(g: &GameSection) -> Result<(), Invalid> {
    match g.name {
        GameKind::TicTacToe => rule(g.size == 3, "game.size", g.size, "tictactoe is 3x3")?,
        GameKind::Connect4 => rule(g.size == 7, "game.size", g.size, "connect4 has 7 columns")?,
        GameKind::Go => {
            let range = format!("go boards are {MIN_SIZE}..={MAX_SIZE}");
            rule(
                (MIN_SIZE..=MAX_SIZE).contains(&g.size),
                "game.size",
                g.size,
                &range,
            )?;
            rule(g.komi.is_finite(), "game.komi", g.komi, "must be a number")?;
            return go_inputs(&g.inputs);
        }
    }
    rule(
        g.komi == 0.0,
        "game.komi",
        g.komi,
        "komi applies to go only",
    )?;
    rule(
        g.inputs.is_plain(),
        "game.inputs",
        format!("{:?}", g.inputs),
        "inputs apply to go only",
    )
}

fn go_inputs(inputs: &GoInputs) -> Result<(), Invalid> {
    inputs.check().map_err(|why| Invalid {
        key: "game.inputs",
        value: format!("{inputs:?}"),
        rule: why.to_string(),
    })
}

fn run(r: &RunSection) -> Result<(), Invalid> {
    non_negative("run.hours", r.hours)
}

fn search(s: &SearchSection) -> Result<(), Invalid> {
    at_least("search.simulations", s.simulations, 1)?;
    at_least("search.cheap_simulations", s.cheap_simulations, 1)?;
    rule(
        s.cheap_simulations <= s.simulations,
        "search.cheap_simulations",
        s.cheap_simulations,
        "must not exceed search.simulations",
    )?;
    let f = s.full_search_fraction;
    rule(
        f > 0.0 && f <= 1.0,
        "search.full_search_fraction",
        f,
        "must be in (0, 1]",
    )?;
    let fork = s.fork_fraction;
    let why = "must be in [0, 1): some games must start fresh";
    rule(
        (0.0..1.0).contains(&fork),
        "search.fork_fraction",
        fork,
        why,
    )?;
    positive("search.c_puct", s.c_puct)?;
    non_negative("search.fpu_reduction", s.fpu_reduction)?;
    positive("search.dirichlet_alpha", s.dirichlet_alpha)?;
    unit("search.dirichlet_weight", s.dirichlet_weight)?;
    at_least("search.gumbel_m", s.gumbel_m, 1)?;
    positive("search.gumbel_c_visit", s.gumbel_c_visit)?;
    positive("search.gumbel_c_scale", s.gumbel_c_scale)?;
    at_least("search.leaves_per_batch", s.leaves_per_batch, 1)?;
    non_negative("search.virtual_loss", s.virtual_loss)
}

fn network(n: &NetSize, game: GameKind) -> Result<(), Invalid> {
    at_least("network.blocks", n.blocks, 1)?;
    at_least("network.channels", n.channels, 1)?;
    at_least("network.policy_channels", n.policy_channels, 1)?;
    at_least("network.value_channels", n.value_channels, 1)?;
    at_least("network.value_hidden", n.value_hidden, 1)?;
    let go = game == GameKind::Go;
    let needs_go = "needs a game with territory and a score (go)";
    rule(
        go || !n.ownership,
        "network.ownership",
        n.ownership,
        needs_go,
    )?;
    rule(go || !n.score, "network.score", n.score, needs_go)
}

fn replay(r: &ReplaySection) -> Result<(), Invalid> {
    at_least("replay.window_min", r.window_min, 1)?;
    at_least("replay.window_max", r.window_max, r.window_min)
}

fn training(t: &TrainingSection, run: &RunSection) -> Result<(), Invalid> {
    at_least("training.batch_size", t.batch_size, 1)?;
    positive("training.learning_rate", t.learning_rate)?;
    lr_decay(t, run)?;
    let d = t.lr_decay_factor;
    rule(
        d > 0.0 && d <= 1.0,
        "training.lr_decay_factor",
        d,
        "must be in (0, 1]",
    )?;
    let m = t.momentum;
    rule(
        (0.0..1.0).contains(&m),
        "training.momentum",
        m,
        "must be in [0, 1)",
    )?;
    non_negative("training.weight_decay", t.weight_decay)?;
    positive("training.train_ratio", t.train_ratio)?;
    unit("training.value_target_mix", t.value_target_mix)?;
    non_negative("training.ownership_weight", t.ownership_weight)?;
    non_negative("training.score_weight", t.score_weight)?;
    at_least("training.checkpoint_every", t.checkpoint_every, 1)
}

/// A step schedule needs its period; a cosine over the budget (`lr_decay_iterations = 0`) a budget.
fn lr_decay(t: &TrainingSection, run: &RunSection) -> Result<(), Invalid> {
    let (key, n) = ("training.lr_decay_iterations", t.lr_decay_iterations);
    match t.lr_schedule {
        LrSchedule::Step => at_least(key, n, 1),
        LrSchedule::Cosine if n == 0 => {
            let why = "a cosine over the whole run needs a budget (--iterations or --hours)";
            rule(run.iterations > 0 || run.hours > 0.0, key, n, why)
        }
        _ => Ok(()),
    }
}

fn selfplay(s: &SelfPlaySection) -> Result<(), Invalid> {
    at_least("selfplay.games_per_iteration", s.games_per_iteration, 1)?;
    at_least("selfplay.parallel_games", s.parallel_games, 1)?;
    at_least("selfplay.threads", s.threads, 1)
}

fn evaluation(e: &EvaluationSection, game: GameKind) -> Result<(), Invalid> {
    at_least("evaluation.every", e.every, 1)?;
    let g = e.gating_threshold;
    rule(
        g > 0.0 && g <= 1.0,
        "evaluation.gating_threshold",
        g,
        "must be in (0, 1]",
    )?;
    if e.gating {
        let why = "gating needs games against the previous network";
        rule(e.games >= 1, "evaluation.games", e.games, why)?;
    }
    let why = "go has no solver; set it to false";
    rule(
        !(e.solver_positions && game == GameKind::Go),
        "evaluation.solver_positions",
        e.solver_positions,
        why,
    )
}
