//! Connect-four's exact knowledge: Pons' six benchmark sets, judged by the solver.

use rzero_engine::Action;
use rzero_engine::oracle::{EvalSample, Judge, Oracle, OracleError};

use super::pons::{PonsSet, SETS};
use super::{Connect4, Solver};

/// Pons' set names, easiest first (as [`SETS`]).
const NAMES: [&str; SETS.len()] = {
    let mut names = [""; SETS.len()];
    let mut i = 0;
    while i < SETS.len() {
        names[i] = SETS[i].file;
        i += 1;
    }
    names
};

impl Oracle for Connect4 {
    const SETS: &'static [&'static str] = &NAMES;
    /// A hundred middle-game positions: hard enough to tell nets apart, quick to solve.
    const EVAL_SAMPLE: Option<EvalSample> = Some(EvalSample {
        set: "Test_L2_R1",
        positions: 100,
    });

    fn set_positions(name: &str) -> Result<Vec<Connect4>, OracleError> {
        let set = PonsSet::named(name).map_err(|e| OracleError::Data(e.0))?;
        let positions = set.positions().map_err(|e| OracleError::Data(e.0))?;
        Ok(positions.into_iter().map(|p| p.game).collect())
    }

    fn set_title(name: &str) -> String {
        PonsSet::named(name).map_or_else(|_| name.to_owned(), PonsSet::title)
    }

    fn judge() -> Option<Box<dyn Judge<Connect4>>> {
        Some(Box::new(Solver::new()))
    }
}

impl Judge<Connect4> for Solver {
    fn optimal_moves(&mut self, position: &Connect4) -> Result<Vec<Action>, OracleError> {
        Ok(self.outcome_actions(position))
    }
}
