//! The games' oracles: tic-tac-toe's set is every reachable position, judged by minimax;
//! connect-four's are Pons' sets, whose judged moves keep the exact scores Pons gives.

use rzero_engine::Game;
use rzero_engine::oracle::{Oracle, OracleError, problem_set};
use rzero_games::connect4::pons::PonsSet;
use rzero_games::connect4::{Connect4, Solver};
use rzero_games::go::Go;
use rzero_games::tictactoe::TicTacToe;

#[test]
fn tictactoe_judges_every_reachable_position() {
    let set = problem_set::<TicTacToe>("all", None).unwrap();
    // 5,478 reachable positions, 958 of them finished.
    assert_eq!(set.problems.len(), 4520);
    assert!(set.problems.iter().all(|p| !p.optimal.is_empty()));
    let empty = set.problems.iter().find(|p| p.position.ply() == 0).unwrap();
    // Every first move draws.
    assert_eq!(empty.optimal.len(), 9);
    let err = problem_set::<TicTacToe>("corners", None).unwrap_err();
    assert!(matches!(err, OracleError::UnknownSet { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        "tictactoe has no solved set 'corners' (known: all)"
    );
}

#[test]
fn connect4_moves_keep_pons_scores() {
    let name = Connect4::EVAL_SAMPLE.unwrap().set;
    let set = problem_set::<Connect4>(name, Some(20)).unwrap();
    let pons = PonsSet::named(name).unwrap().positions().unwrap();
    assert_eq!(set.name, "Test_L2_R1 (Middle-Easy)");
    assert_eq!(set.problems.len(), 20);
    let mut solver = Solver::new();
    for (problem, truth) in set.problems.iter().zip(&pons) {
        assert!(!problem.optimal.is_empty(), "{}", truth.moves);
        for &action in &problem.optimal {
            let mut child = problem.position;
            child.play(action);
            // After an outcome-keeping move the opponent faces the opposite class.
            let child_class = match child.status().value_for(child.to_move()) {
                Some(v) => v as i32,
                None => solver.solve(&child).signum(),
            };
            assert_eq!(child_class, -truth.score.signum(), "{}", truth.moves);
        }
    }
}

#[test]
fn go_has_no_oracle() {
    assert!(Go::SETS.is_empty());
    assert!(Go::EVAL_SAMPLE.is_none());
    assert!(Go::judge().is_none());
}
