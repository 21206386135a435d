//! How long a run goes: `[run]`'s iterations and hours, and how much of that a run has spent.

use rzero_engine::run::RunState;

/// How long a run goes, from its `[run]` section.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct RunBudget {
    /// Total iterations, if limited.
    pub iterations: Option<u64>,
    /// Total wall seconds, if limited.
    pub seconds: Option<f64>,
}

impl RunBudget {
    /// The budget of `[run]` (0 means unlimited).
    pub fn new(iterations: u64, hours: f64) -> RunBudget {
        RunBudget {
            iterations: (iterations > 0).then_some(iterations),
            seconds: (hours > 0.0).then_some(hours * 3600.0),
        }
    }

    /// Whether a run in `state` is done. A time budget is spent once one more iteration, as long
    /// as the slowest of the recent ones ([`RunState::expected_iteration_seconds`]), would
    /// overrun it: a 2-hour run then ends within 2 hours instead of one iteration after.
    pub fn is_spent(&self, state: &RunState) -> bool {
        let next = state.expected_iteration_seconds();
        self.iterations.is_some_and(|n| state.iteration >= n)
            || self.seconds.is_some_and(|s| state.wall_seconds + next >= s)
    }

    /// The share of the budget a run in `state` has spent, in [0, 1]: the larger of its
    /// iterations' and its wall time's; 0 when unlimited.
    pub fn share_spent(&self, state: &RunState) -> f64 {
        let by_iterations = self
            .iterations
            .map_or(0.0, |n| state.iteration as f64 / n as f64);
        let by_time = self.seconds.map_or(0.0, |s| state.wall_seconds / s);
        by_iterations.max(by_time).min(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;
    use rzero_engine::run::RECENT_ITERATIONS;

    /// A state after the iterations of `seconds`, the budget's view of a run.
    fn after(seconds: &[f64]) -> RunState {
        after_keeping(seconds, RECENT_ITERATIONS)
    }

    /// [`after`] for a run that keeps `keep` iteration times.
    fn after_keeping(seconds: &[f64], keep: usize) -> RunState {
        let config = Config::preset(crate::config::GameKind::TicTacToe, None).unwrap();
        let mut state = crate::rundir::initial_state(&config);
        for &s in seconds {
            state.iteration += 1;
            state.add_iteration_time(s, 2.0, keep);
        }
        state
    }

    #[test]
    fn budget_zero_means_unlimited() {
        let mut state = after(&[1e9]);
        state.iteration = 1_000_000;
        assert!(!RunBudget::new(0, 0.0).is_spent(&state));
        assert!(RunBudget::new(3, 0.0).is_spent(&after(&[0.0; 3])));
        assert!(!RunBudget::new(3, 0.0).is_spent(&after(&[1e9, 1e9])));
        assert!(RunBudget::new(0, 1.0).is_spent(&after(&[3600.0])));
        // Time already spent with nothing to predict the next iteration from.
        let mut fresh = after(&[]);
        fresh.wall_seconds = 3599.0;
        assert!(!RunBudget::new(0, 1.0).is_spent(&fresh));
    }

    #[test]
    fn time_budget_skips_an_iteration_that_would_overrun() {
        // 10 iterations of 300 s: an 11th would end at 3,300 s, in time.
        assert!(!RunBudget::new(0, 1.0).is_spent(&after(&[300.0; 10])));
        // 11 in 3,290 s; a 12th as long as the slowest recent one (300 s) ends at 3,590 s.
        let mut times = vec![300.0; 10];
        times.push(290.0);
        assert!(!RunBudget::new(0, 1.0).is_spent(&after(&times)));
        // 11 in 3,160 s, the latest 10 of 300 s but one of 440 s: the mean (287 s) would start a
        // 12th, which may take 440 s and end at 3,600 s.
        let mut times = vec![20.0, 300.0, 300.0, 300.0, 440.0];
        times.extend([300.0; 6]);
        assert!(RunBudget::new(0, 1.0).is_spent(&after(&times)));
    }

    #[test]
    fn only_the_latest_iterations_set_the_expected_time() {
        let mut times = vec![1000.0];
        times.extend([10.0; RECENT_ITERATIONS]);
        let state = after(&times);
        assert_eq!(state.recent_iteration_seconds.len(), RECENT_ITERATIONS);
        assert_eq!(state.expected_iteration_seconds(), 10.0);
        // A run from before the recent times were kept falls back on its mean.
        let mut old = state.clone();
        old.recent_iteration_seconds.clear();
        assert_eq!(old.expected_iteration_seconds(), 1100.0 / 11.0);
        // A run that evaluates every 20 iterations keeps 20, so the slow one stays in view.
        let mut times = vec![500.0];
        times.extend([10.0; 20]);
        let expect = |t: &[f64], keep| after_keeping(t, keep).expected_iteration_seconds();
        assert_eq!(expect(&times[..20], 20), 500.0);
        assert_eq!(expect(&times[..20], 10), 10.0);
        assert_eq!(expect(&times, 20), 10.0);
        let kept = after_keeping(&times, 1000).recent_iteration_seconds.len();
        assert_eq!(kept, 21);
    }

    #[test]
    fn share_spent_is_the_larger_of_iterations_and_time() {
        let state = after(&[900.0, 900.0]);
        assert_eq!(RunBudget::new(0, 0.0).share_spent(&state), 0.0);
        assert_eq!(RunBudget::new(8, 0.0).share_spent(&state), 0.25);
        assert_eq!(RunBudget::new(0, 1.0).share_spent(&state), 0.5);
        assert_eq!(RunBudget::new(0, 0.25).share_spent(&state), 1.0);
    }
}
