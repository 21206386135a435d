//! A perfect connect-four solver in the style of Pascal Pons': bitboard negamax with alpha-beta,
//! a transposition table of lower and upper bounds (mirror images sharing an entry, with the
//! column that proved the bound tried first next time), pruning of moves that lose at once,
//! moves ordered by the winning cells they create (centre first on ties), bounds from follow-up
//! strategies (Allis' claimeven), enhanced transposition cutoffs, and an outer search that
//! narrows the score with null windows. [`Solver::perfect_move`] plays: it takes the first
//! moves from an opening book and otherwise tests one column after another.
//!
//! Scores follow Pons (see `data/connect4/README.md`): from the side to move's point of
//! view, positive when it wins, `22 - ` the winner's stone count at the end (so a quicker win
//! scores higher), 0 for a draw, negative when it loses.

use std::fmt;

use rzero_engine::{Action, Game, Status};

use super::Connect4;
use super::board::{Bitboard, CELLS, WIDTH, column_mask, column_of, symmetric_key};
use super::book::{BOOK_PLY, book_move};
use super::move_order::{CENTRE_FIRST, MoveSorter};
use super::outcome::Outcome;
use super::table::{Bound, Table};

/// `log2` of the default table size: 2^24 slots of 8 bytes (128 MiB).
const DEFAULT_TABLE_LOG2: u32 = 24;
/// Enhanced transposition cutoffs are tried in positions of fewer stones than this: deeper
/// down, subtrees are too small to repay seven table probes.
const ETC_MAX_MOVES: i32 = 26;
/// No score is larger in magnitude (a player has 21 stones).
const SCORE_BOUND: i32 = (CELLS as i32) / 2;

/// Score of the side to move when it wins with its next stone, `moves` plies having been played.
fn win_now_score(moves: u32) -> i32 {
    (CELLS as i32 + 1 - moves as i32) / 2
}

/// Score of the side to move in a finished game: 0 for a draw, otherwise a loss (the opponent
/// completed four with its last stone).
fn finished_score(game: &Connect4) -> Option<i32> {
    match game.status() {
        Status::Ongoing => None,
        Status::Draw => Some(0),
        Status::Won(_) => Some(-win_now_score(game.board().moves - 1)),
    }
}

/// A connect-four solver. It keeps its transposition table between calls, which speeds up
/// related positions; the table only ever holds exact bounds, so results never depend on it.
pub struct Solver {
    table: Table,
    nodes: u64,
}

impl fmt::Debug for Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Solver")
            .field("table_entries", &self.table.len())
            .field("nodes", &self.nodes)
            .finish()
    }
}

impl Default for Solver {
    fn default() -> Self {
        Solver::new()
    }
}

impl Solver {
    /// A solver with a 128 MiB transposition table (2^24 entries).
    pub fn new() -> Solver {
        Solver::with_table_log2(DEFAULT_TABLE_LOG2)
    }

    /// A solver with a table of `2^log2` entries of 8 bytes; `log2` is clamped to `10..=30`.
    pub fn with_table_log2(log2: u32) -> Solver {
        Solver {
            table: Table::new(log2),
            nodes: 0,
        }
    }

    /// Empties the transposition table and zeroes the node count. This writes the whole table
    /// (128 MiB by default: milliseconds), so reset between unrelated searches only if needed.
    pub fn reset(&mut self) {
        self.table.clear();
        self.nodes = 0;
    }

    /// Positions searched since creation or the last [`Solver::reset`].
    pub fn nodes(&self) -> u64 {
        self.nodes
    }

    /// The exact Pons score of `game` for the side to move. A finished game scores 0 for a
    /// draw and minus the winner's score otherwise.
    pub fn solve(&mut self, game: &Connect4) -> i32 {
        finished_score(game).unwrap_or_else(|| self.search(game.board(), -SCORE_BOUND, SCORE_BOUND))
    }

    /// Whether the side to move wins, draws or loses with perfect play: a cheaper search than
    /// [`Solver::solve`], which also finds how fast.
    pub fn solve_outcome(&mut self, game: &Connect4) -> Outcome {
        let score = finished_score(game).unwrap_or_else(|| self.search(game.board(), -1, 1));
        Outcome::of_score(score)
    }

    /// The score, for the side to move, of playing each column: `None` for full columns (all
    /// `None` once the game is over).
    pub fn analyze(&mut self, game: &Connect4) -> [Option<i32>; WIDTH] {
        self.score_columns(game, -SCORE_BOUND, SCORE_BOUND)
    }

    /// Every column whose score is the best (in increasing order; empty once the game is over).
    pub fn best_actions(&mut self, game: &Connect4) -> Vec<Action> {
        best_of(self.analyze(game))
    }

    /// Every column that keeps the best outcome class (a win if one exists, else a draw if one
    /// exists), however fast: the moves a perfect player may make without changing the result.
    pub fn outcome_actions(&mut self, game: &Connect4) -> Vec<Action> {
        best_of(self.outcome_columns(game))
    }

    /// The outcome class, for the side to move, of playing each column: `None` for full columns
    /// (all `None` once the game is over). Cheaper than [`Solver::analyze`].
    pub fn outcome_columns(&mut self, game: &Connect4) -> [Option<Outcome>; WIDTH] {
        self.score_columns(game, -1, 1)
            .map(|s| s.map(Outcome::of_score))
    }

    /// The move of a perfect player and the outcome it keeps: a winning move if there is one,
    /// else a drawing move, else a move losing as late as possible, so that a fallible opponent
    /// must still find the win. Among several, the first in `order` (a permutation of the
    /// columns): a random order makes a uniformly random choice, except in the opening book's
    /// positions of four stones, which keep one best move. `None` once the game is over.
    ///
    /// Cheaper than [`Solver::outcome_actions`]: null-window tests of one column after another
    /// stop at the first that keeps the outcome, and only a lost position needs exact scores.
    /// The first moves come from the book.
    pub fn perfect_move(&mut self, game: &Connect4, order: &[usize]) -> Option<(Action, Outcome)> {
        if game.status().is_over() {
            return None;
        }
        let board = game.board();
        if board.moves <= BOOK_PLY {
            return book_move(board, order);
        }
        let playable: Vec<usize> = order
            .iter()
            .copied()
            .filter(|&c| board.can_play(c))
            .collect();
        for (threshold, outcome) in [(1, Outcome::Win), (0, Outcome::Draw)] {
            if let Some(&col) = playable
                .iter()
                .find(|&&col| self.column_reaches(board, col, threshold))
            {
                return Some((col, outcome));
            }
        }
        let score = self.search(board, -SCORE_BOUND, -1);
        let col = playable
            .into_iter()
            .find(|&col| self.column_reaches(board, col, score))?;
        Some((col, Outcome::Loss))
    }

    /// The exact score of an unfinished `game` and the first column in `order` reaching it.
    pub(super) fn best_column(
        &mut self,
        game: &Connect4,
        order: &[usize],
    ) -> Option<(Action, i32)> {
        if game.status().is_over() {
            return None;
        }
        let board = game.board();
        let score = self.search(board, -SCORE_BOUND, SCORE_BOUND);
        let col = order
            .iter()
            .copied()
            .filter(|&c| board.can_play(c))
            .find(|&col| self.column_reaches(board, col, score))?;
        Some((col, score))
    }

    /// Whether playing `col` scores at least `threshold` for the side to move.
    fn column_reaches(&mut self, board: &Bitboard, col: usize, threshold: i32) -> bool {
        if board.is_winning_move(col) {
            return win_now_score(board.moves) >= threshold;
        }
        let mut child = *board;
        child.play(board.drop_cell(col));
        -self.search(&child, -threshold, 1 - threshold) >= threshold
    }

    /// Scores each playable column, searching children within `lo..=hi` (see `search`).
    fn score_columns(&mut self, game: &Connect4, lo: i32, hi: i32) -> [Option<i32>; WIDTH] {
        let mut scores = [None; WIDTH];
        if game.status().is_over() {
            return scores;
        }
        let board = game.board();
        for (col, score) in scores.iter_mut().enumerate() {
            if !board.can_play(col) {
                continue;
            }
            *score = Some(if board.is_winning_move(col) {
                win_now_score(board.moves)
            } else {
                let mut child = *board;
                child.play(board.drop_cell(col));
                -self.search(&child, -hi, -lo)
            });
        }
        scores
    }

    /// The score of an unfinished position if it lies in `lo..=hi`; otherwise at most `lo` or at
    /// least `hi`, on the score's side (so the sign is right for `lo = -1, hi = 1`). Null-window
    /// probes bisect the interval of possible scores, trying values nearer 0 first.
    fn search(&mut self, board: &Bitboard, lo: i32, hi: i32) -> i32 {
        if board.can_win_next() {
            return win_now_score(board.moves);
        }
        let moves = board.moves as i32;
        let mut min = (-(CELLS as i32 - moves) / 2).max(lo);
        let mut max = ((CELLS as i32 + 1 - moves) / 2).min(hi);
        while min < max {
            let mut probe = min + (max - min) / 2;
            if probe <= 0 && min / 2 < probe {
                probe = min / 2;
            } else if probe >= 0 && max / 2 > probe {
                probe = max / 2;
            }
            let score = self.negamax(board, probe, probe + 1);
            if score <= probe {
                max = score;
            } else {
                min = score;
            }
        }
        min
    }

    /// Alpha-beta negamax: the exact score if it lies strictly between `alpha` and `beta`, else a
    /// bound on the same side. The side to move must not be able to win at once.
    fn negamax(&mut self, board: &Bitboard, mut alpha: i32, mut beta: i32) -> i32 {
        debug_assert!(alpha < beta && !board.can_win_next());
        self.nodes += 1;
        let first_node = self.nodes;
        let moves = board.moves as i32;
        let candidates = board.non_losing_moves();
        if candidates == 0 {
            return -(CELLS as i32 - moves) / 2; // the opponent wins with its next stone
        }
        if moves >= CELLS as i32 - 2 {
            return 0; // neither side can complete four with the last two stones
        }
        // A position and its mirror image share an entry, its column stored as the smaller key's.
        let (key, mirrored) = symmetric_key(board.key());
        // The entry is far away in memory: start loading it, then do what needs no memory.
        self.table.prefetch(key);
        // The opponent cannot win with its next stone, nor we with ours: bound the score.
        let mut floor = -(CELLS as i32 - 2 - moves) / 2;
        let mut ceiling = (CELLS as i32 - 1 - moves) / 2;
        let (follow_floor, follow_ceiling) = board.follow_up_bounds();
        floor = floor.max(follow_floor.unwrap_or(floor));
        ceiling = ceiling.min(follow_ceiling.unwrap_or(ceiling));
        if alpha.max(floor) >= beta.min(ceiling) {
            return alpha.max(floor).min(ceiling);
        }
        let entry = self.table.get(key);
        match entry.map(|e| e.bound) {
            Some(Bound::Lower(score)) => floor = floor.max(score),
            Some(Bound::Upper(score)) => ceiling = ceiling.min(score),
            None => {}
        }
        alpha = alpha.max(floor);
        beta = beta.min(ceiling);
        if alpha >= beta {
            return alpha.min(ceiling);
        }
        let mut rest = candidates;
        while rest != 0 {
            let cell = rest & rest.wrapping_neg();
            rest ^= cell;
            self.table.prefetch(symmetric_key(board.child_key(cell)).0);
        }
        let orient = |col: usize| if mirrored { WIDTH - 1 - col } else { col };
        let hint = entry.and_then(|e| e.best).map(orient);
        let sorter = order_moves(board, candidates, hint);
        let mut best = hint;
        let mut cutoff = if moves < ETC_MAX_MOVES {
            self.known_cutoff(board, &sorter, beta)
        } else {
            None
        };
        if cutoff.is_none() {
            for cell in sorter.iter() {
                let mut child = *board;
                child.play(cell);
                let score = -self.negamax(&child, -beta, -alpha);
                if score >= beta {
                    cutoff = Some((cell, score));
                    break;
                }
                if score > alpha {
                    alpha = score;
                    best = Some(column_of(cell));
                }
            }
        }
        let work = self.nodes - first_node + 1;
        if let Some((cell, score)) = cutoff {
            let col = Some(orient(column_of(cell)));
            self.table.put(key, Bound::Lower(score), col, work);
            return score;
        }
        self.table
            .put(key, Bound::Upper(alpha), best.map(orient), work);
        alpha
    }

    /// Enhanced transposition cutoff: a move whose position the table already bounds low enough
    /// for the opponent that it refutes `beta` at once, with our score, saving the search of the
    /// moves ordered before it.
    fn known_cutoff(&self, board: &Bitboard, sorter: &MoveSorter, beta: i32) -> Option<(u64, i32)> {
        sorter.iter().find_map(|cell| {
            let entry = self.table.get(symmetric_key(board.child_key(cell)).0)?;
            match entry.bound {
                Bound::Upper(score) if -score >= beta => Some((cell, -score)),
                _ => None,
            }
        })
    }
}

/// The candidate moves, best first: the table's hint, then by the winning cells each creates
/// (Pons), centre first among equals.
fn order_moves(board: &Bitboard, candidates: u64, hint: Option<usize>) -> MoveSorter {
    let mut sorter = MoveSorter::new();
    for col in CENTRE_FIRST {
        let cell = candidates & column_mask(col);
        if cell != 0 {
            let score = if hint == Some(col) {
                u32::MAX
            } else {
                board.move_score(cell)
            };
            sorter.add(cell, score);
        }
    }
    sorter
}

/// The indices of the largest present values, in increasing order.
fn best_of<T: Ord + Copy>(values: [Option<T>; WIDTH]) -> Vec<Action> {
    let best = values.iter().flatten().max().copied();
    (0..WIDTH)
        .filter(|&col| best.is_some() && values[col] == best)
        .collect()
}
