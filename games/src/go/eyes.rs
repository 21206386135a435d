//! True eyes: the points a player should not fill (filling one's own eye can only throw a
//! living group away), by the usual diagonal rule.
//!
//! An empty point is a true eye of `colour` when every on-board neighbour is a stone of that
//! colour and either those stones are all one chain (nothing to connect), or the opponent holds
//! few enough of the diagonal points to leave the surrounding stones connectable: none on the
//! edge or in the corner, at most one of the four in the middle. Otherwise the eye is false: the
//! opponent can cut through it and capture part of the wall.

use super::board::{BORDER, Board, EMPTY, NONE};

/// Whether the empty point `p` is a true eye of `colour` (`BLACK` or `WHITE`).
pub(crate) fn is_true_eye(board: &Board, p: usize, colour: u8) -> bool {
    if board.colour(p) != EMPTY {
        return false;
    }
    let mut chain = NONE;
    let mut one_chain = true;
    for q in board.neighbours(p) {
        match board.colour(q) {
            BORDER => {}
            c if c == colour => {
                let root = board.chain_of(q);
                one_chain &= chain == NONE || chain == root;
                chain = root;
            }
            _ => return false,
        }
    }
    if one_chain {
        return true;
    }
    let (mut theirs, mut off_board) = (0, 0);
    for q in board.diagonals(p) {
        match board.colour(q) {
            BORDER => off_board += 1,
            EMPTY => {}
            c if c != colour => theirs += 1,
            _ => {}
        }
    }
    let allowed = if off_board > 0 { 0 } else { 1 };
    theirs <= allowed
}
