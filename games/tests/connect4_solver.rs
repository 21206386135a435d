//! The connect-four solver against Pascal Pons' benchmark sets (exact scores computed by his
//! solver), and the consistency of `analyze`, `best_actions` and `outcome_actions` with `solve`.

use crate::connect4_support::{PonsCase, pons_set};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::seq::index::sample;
use rzero_engine::Game;
use rzero_games::connect4::{Connect4, Outcome, Solver, book, book_build};

/// Solves every case and reports every mismatch at once.
fn check_scores(set: &str, cases: &[PonsCase]) {
    let mut solver = Solver::new();
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|case| {
            let got = solver.solve(&case.game);
            (got != case.score).then(|| format!("{} {} (solver: {got})", case.moves, case.score))
        })
        .collect();
    assert!(wrong.is_empty(), "{set}: {} wrong: {wrong:?}", wrong.len());
}

/// `count` cases of a set drawn with a fixed seed.
fn sample_of(set: &str, count: usize, seed: u64) -> Vec<PonsCase> {
    let mut cases = pons_set(set);
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut picked = sample(&mut rng, cases.len(), count).into_vec();
    picked.sort_unstable();
    picked
        .into_iter()
        .rev()
        .map(|i| cases.swap_remove(i))
        .collect()
}

#[test]
fn end_easy_scores_are_exact() {
    check_scores("Test_L3_R1", &pons_set("Test_L3_R1"));
}

#[test]
fn middle_easy_scores_are_exact() {
    check_scores("Test_L2_R1", &pons_set("Test_L2_R1"));
}

#[test]
fn middle_medium_scores_are_exact() {
    check_scores("Test_L2_R2", &pons_set("Test_L2_R2"));
}

#[test]
fn begin_sets_sample_scores_are_exact() {
    // Samples, not whole sets: Begin-Hard positions are the solver's slowest by far.
    for (set, count) in [("Test_L1_R1", 500), ("Test_L1_R2", 40), ("Test_L1_R3", 3)] {
        check_scores(set, &sample_of(set, count, 0xC4));
    }
}

/// Every position of an L1 set (about 1 s for Begin-Easy, 5 min for Begin-Medium, 1.5 h for
/// Begin-Hard). Run one with e.g. `cargo test --release -p rzero-games --test integration
/// connect4_solver::begin_easy_full -- --ignored`.
#[test]
#[ignore]
fn begin_easy_full_scores_are_exact() {
    check_scores("Test_L1_R1", &pons_set("Test_L1_R1"));
}

/// See [`begin_easy_full_scores_are_exact`].
#[test]
#[ignore]
fn begin_medium_full_scores_are_exact() {
    check_scores("Test_L1_R2", &pons_set("Test_L1_R2"));
}

/// See [`begin_easy_full_scores_are_exact`].
#[test]
#[ignore]
fn begin_hard_full_scores_are_exact() {
    check_scores("Test_L1_R3", &pons_set("Test_L1_R3"));
}

/// `analyze`'s best column score is the position's score; `best_actions` are exactly the columns
/// reaching it, and each really does (its child scores minus the parent's); `outcome_actions`
/// are the columns keeping the outcome class.
fn check_move_analysis(solver: &mut Solver, game: &Connect4, score: i32) {
    let columns = solver.analyze(game);
    for (col, s) in columns.iter().enumerate() {
        assert_eq!(s.is_some(), game.is_legal(col), "{game}\ncolumn {col}");
    }
    let best = columns.iter().flatten().max().copied();
    assert_eq!(best, Some(score), "{game}\nanalysis {columns:?}");
    let best_actions = solver.best_actions(game);
    let expected: Vec<usize> = (0..7).filter(|&c| columns[c] == Some(score)).collect();
    assert_eq!(best_actions, expected, "{game}");
    for &col in &best_actions {
        let mut child = *game;
        child.play(col);
        assert_eq!(-solver.solve(&child), score, "{game}\nbest column {col}");
    }
    let keep: Vec<usize> = (0..7)
        .filter(|&c| columns[c].map(Outcome::of_score) == Some(Outcome::of_score(score)))
        .collect();
    assert_eq!(solver.outcome_actions(game), keep, "{game}");
    assert_eq!(
        solver.solve_outcome(game),
        Outcome::of_score(score),
        "{game}"
    );
}

#[test]
fn move_analysis_agrees_with_scores() {
    let mut solver = Solver::new();
    for (set, count) in [("Test_L3_R1", 100), ("Test_L2_R1", 100), ("Test_L2_R2", 30)] {
        for case in sample_of(set, count, 7) {
            check_move_analysis(&mut solver, &case.game, case.score);
        }
    }
}

#[test]
fn blog_examples() {
    let mut solver = Solver::new();
    let score = |solver: &mut Solver, moves| solver.solve(&Connect4::from_moves(moves).unwrap());
    assert_eq!(score(&mut solver, "4455"), 18);
    assert_eq!(score(&mut solver, "44455554221"), -15);
}

/// The column scores of the empty board (Pons' blog): only the centre wins. Minutes:
/// `cargo test --release -p rzero-games --test integration connect4_solver::empty_board --
/// --ignored`.
#[test]
#[ignore]
fn empty_board_column_scores() {
    let mut solver = Solver::new();
    let empty = Connect4::default();
    let expected = [-2, -1, 0, 1, 0, -1, -2].map(Some);
    assert_eq!(solver.analyze(&empty), expected);
    assert_eq!(solver.best_actions(&empty), vec![3]);
}

#[test]
fn finished_games_score_their_result() {
    let mut solver = Solver::new();
    // The first player completes a column with its fourth stone (22 - 4 = 18 for the winner).
    let won = Connect4::from_moves("1212121").unwrap();
    assert_eq!(solver.solve(&won), -18);
    assert_eq!(solver.solve_outcome(&won), Outcome::Loss);
    assert_eq!(solver.analyze(&won), [None; 7]);
    assert!(solver.best_actions(&won).is_empty());
    // The position before it: the winning column scores 18.
    let before = Connect4::from_moves("121212").unwrap();
    assert_eq!(solver.solve(&before), 18);
    assert_eq!(solver.best_actions(&before), vec![0]);
}

/// The player's move keeps the outcome of Pons' score and, in a lost position, loses slowest:
/// the exact score of the move (minus the reply's) is the position's when lost, of the same
/// class otherwise.
fn check_perfect_move(solver: &mut Solver, case: &PonsCase, order: &[usize]) {
    let (col, outcome) = solver.perfect_move(&case.game, order).unwrap();
    let expected = Outcome::of_score(case.score);
    assert_eq!(outcome, expected, "{} {}", case.moves, case.score);
    let mut child = case.game;
    child.play(col);
    let score = -solver.solve(&child);
    if expected == Outcome::Loss {
        assert_eq!(score, case.score, "{} column {}", case.moves, col + 1);
    } else {
        assert_eq!(
            Outcome::of_score(score),
            expected,
            "{} column {}",
            case.moves,
            col + 1
        );
    }
}

#[test]
fn perfect_moves_keep_the_outcome() {
    let mut solver = Solver::new();
    let mut rng = SmallRng::seed_from_u64(11);
    let sets = [
        ("Test_L3_R1", 300),
        ("Test_L2_R1", 100),
        ("Test_L2_R2", 60),
        ("Test_L1_R1", 100),
    ];
    for (set, count) in sets {
        for case in sample_of(set, count, 3) {
            let mut order: Vec<usize> = (0..7).collect();
            order.shuffle(&mut rng);
            check_perfect_move(&mut solver, &case, &order);
        }
    }
}

/// Every choice among several good moves is the first good one in the order given.
#[test]
fn perfect_moves_follow_the_order() {
    let mut solver = Solver::new();
    for case in sample_of("Test_L2_R1", 40, 5) {
        let outcome = Outcome::of_score(case.score);
        let keep = |solver: &mut Solver, col: usize| {
            let mut child = case.game;
            child.play(col);
            let score = -solver.solve(&child);
            match outcome {
                Outcome::Loss => score == case.score,
                _ => Outcome::of_score(score) == outcome,
            }
        };
        let good: Vec<usize> = (0..7)
            .filter(|&c| case.game.is_legal(c) && keep(&mut solver, c))
            .collect();
        for first in 0..7 {
            let order: Vec<usize> = (0..7).map(|c| (c + first) % 7).collect();
            let expected = order.iter().copied().find(|c| good.contains(c)).unwrap();
            let (col, _) = solver.perfect_move(&case.game, &order).unwrap();
            assert_eq!(col, expected, "{} order {order:?}", case.moves);
        }
    }
}

/// The opening book agrees with every position of Pons' sets it covers (256 of up to four
/// stones), and the player's moves there keep the outcome by the book's own scores (by the
/// solver's exact ones for Begin-Easy's positions of four stones).
#[test]
fn opening_book_matches_pons_scores() {
    let mut solver = Solver::new();
    let mut checked = 0;
    for set in ["Test_L1_R1", "Test_L1_R2", "Test_L1_R3"] {
        for case in pons_set(set) {
            let Some(score) = book::score(&case.game) else {
                continue;
            };
            assert_eq!(score, case.score, "{set} {}", case.moves);
            let (col, outcome) = solver
                .perfect_move(&case.game, &[3, 2, 4, 1, 5, 0, 6])
                .unwrap();
            assert_eq!(outcome, Outcome::of_score(score), "{}", case.moves);
            let mut child = case.game;
            child.play(col);
            if let Some(reply) = book::score(&child) {
                assert_eq!(
                    Outcome::of_score(-reply),
                    outcome,
                    "{} column {}",
                    case.moves,
                    col + 1
                );
            } else if set == "Test_L1_R1" {
                // A book column of four stones reaches the exact score (these solve quickly).
                let reply = solver.solve(&child);
                assert_eq!(-reply, score, "{} column {}", case.moves, col + 1);
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 256);
    // The empty board: only the centre wins (Pons' column scores -2 -1 0 1 0 -1 -2).
    let empty = Connect4::default();
    assert_eq!(book::score(&empty), Some(1));
    assert_eq!(
        solver.perfect_move(&empty, &[0, 1, 2, 3, 4, 5, 6]),
        Some((3, Outcome::Win))
    );
}

/// Regenerates the opening book and checks that it is the embedded one: about an hour on one
/// core. With `C4_BOOK_OUT` set, first writes the new book there (atomically):
/// `C4_BOOK_OUT=games/src/connect4/book.txt cargo test --release -p rzero-games --test
/// connect4_solver opening_book_regenerates -- --ignored --nocapture`.
#[test]
#[ignore]
fn opening_book_regenerates() {
    let text = book_build::generate(|n, moves| {
        if n % 25 == 0 {
            eprintln!("{n} positions solved (last {moves})");
        }
    });
    if let Some(path) = std::env::var_os("C4_BOOK_OUT") {
        let path = std::path::PathBuf::from(path);
        let partial = path.with_extension("tmp");
        std::fs::write(&partial, &text).expect("writing the book");
        std::fs::rename(&partial, &path).expect("moving the book into place");
    }
    assert_eq!(text, include_str!("../src/connect4/book.txt"));
}
