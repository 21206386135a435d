//! The terminal display of a run: one bar for the run (iteration, losses, ETA) and one for the
//! current iteration's games (games/target, positions per second).
//! (The bars' style is the engine's, [`rzero_engine::report::progress`].)

use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use rzero_engine::report::progress::{style, target};
use rzero_engine::run::metrics::IterationMetrics;

use crate::budget::RunBudget;

/// The progress bars of a run.
pub struct Progress {
    multi: MultiProgress,
    run: ProgressBar,
    games: ProgressBar,
    budget: RunBudget,
    iteration_start: Instant,
}

impl Progress {
    /// Bars on stderr (drawn only on a terminal), or hidden ones.
    pub fn new(budget: RunBudget, visible: bool) -> Progress {
        let multi = MultiProgress::with_draw_target(target(visible));
        let run = multi.add(ProgressBar::new(0));
        run.set_style(run_style(&budget));
        match (budget.iterations, budget.seconds) {
            (Some(n), _) => run.set_length(n),
            (None, Some(s)) => run.set_length(s as u64),
            (None, None) => run.enable_steady_tick(Duration::from_millis(250)),
        }
        let games = multi.add(ProgressBar::new(0));
        games.set_style(style(
            "  games {pos}/{len} [{bar:30.green/white}] {msg}  ({elapsed})",
        ));
        Progress {
            multi,
            run,
            games,
            budget,
            iteration_start: Instant::now(),
        }
    }

    /// Shows the start of `iteration` (0-based), which will play `games` games; `wall_seconds`
    /// is the run's time so far.
    pub fn start_iteration(&mut self, iteration: u64, games: u64, wall_seconds: f64) {
        self.iteration_start = Instant::now();
        self.run.set_prefix(format!("iteration {}", iteration + 1));
        self.set_run_position(iteration, wall_seconds);
        self.games.reset();
        self.games.set_length(games);
        self.games.set_message("");
    }

    /// Reports self-play progress within the iteration: games finished and positions played.
    pub fn games(&self, finished: u64, positions: u64) {
        self.games.set_position(finished);
        let secs = self.iteration_start.elapsed().as_secs_f64();
        if secs > 0.0 {
            let rate = positions as f64 / secs;
            self.games.set_message(format!("{rate:.0} positions/s"));
        }
    }

    /// Reports the latest training losses.
    pub fn losses(&self, total: f64, value: f64, policy: f64) {
        self.run.set_message(format!(
            "loss {total:.3} (value {value:.3}, policy {policy:.3})"
        ));
    }

    /// Shows a finished iteration.
    pub fn finish_iteration(&self, m: &IterationMetrics) {
        self.set_run_position(m.iteration + 1, m.wall_seconds);
        if let (Some(t), Some(v), Some(p)) = (m.loss_total, m.loss_value, m.loss_policy) {
            self.losses(t, v, p);
        }
    }

    /// Prints a line above the bars.
    pub fn println(&self, line: &str) {
        self.multi.suspend(|| eprintln!("{line}"));
    }

    /// Removes the bars.
    pub fn clear(&self) {
        self.games.finish_and_clear();
        self.run.finish_and_clear();
    }

    fn set_run_position(&self, iterations_done: u64, wall_seconds: f64) {
        match (self.budget.iterations, self.budget.seconds) {
            (Some(_), _) | (None, None) => self.run.set_position(iterations_done),
            (None, Some(s)) => {
                self.run.set_position(wall_seconds.min(s) as u64);
                let left = Duration::from_secs_f64((s - wall_seconds).max(0.0));
                self.run.set_prefix(format!(
                    "iteration {}, {} left",
                    iterations_done + 1,
                    indicatif::HumanDuration(left)
                ));
            }
        }
    }
}

fn run_style(budget: &RunBudget) -> ProgressStyle {
    match (budget.iterations, budget.seconds) {
        (Some(_), _) => style("{prefix} [{bar:30.cyan/blue}] {pos}/{len} ETA {eta}  {msg}"),
        (None, Some(_)) => style("{prefix} [{bar:30.cyan/blue}]  {msg}"),
        (None, None) => style("{prefix} {spinner}  {msg}"),
    }
}
