//! The connect-four bitboard in Pascal Pons' layout, shared by the game and the solver.
//!
//! Column `c` owns bits `7c..7c+7`: six cells from the bottom up plus one always-empty sentinel bit,
//! which keeps shifted patterns from wrapping from one column into the next. A position is two
//! words: the stones of the side to move and the mask of all stones.

/// Columns of the board.
pub(crate) const WIDTH: usize = 7;
/// Rows of the board.
pub(crate) const HEIGHT: usize = 6;
/// Cells of the board.
pub(crate) const CELLS: usize = WIDTH * HEIGHT;
/// Bits per column, the sentinel included.
const STRIDE: usize = HEIGHT + 1;

/// The bottom cell of every column.
const BOTTOM: u64 = {
    let mut mask = 0;
    let mut col = 0;
    while col < WIDTH {
        mask |= 1 << (col * STRIDE);
        col += 1;
    }
    mask
};
/// Every real cell (sentinels excluded).
const BOARD: u64 = BOTTOM * ((1 << HEIGHT) - 1);
/// The cells of rows 1, 3 and 5, counting from 1 at the bottom.
const ODD_ROWS: u64 = BOTTOM * 0b01_0101;
/// The cells of rows 2, 4 and 6.
const EVEN_ROWS: u64 = ODD_ROWS << 1;

/// Bit index of the cell at `row` (0 = bottom) of `col`.
pub(crate) const fn bit_index(col: usize, row: usize) -> usize {
    col * STRIDE + row
}

/// The six cells of `col`.
pub(crate) const fn column_mask(col: usize) -> u64 {
    ((1 << HEIGHT) - 1) << (col * STRIDE)
}

const fn top_cell(col: usize) -> u64 {
    1 << bit_index(col, HEIGHT - 1)
}

const fn bottom_cell(col: usize) -> u64 {
    1 << bit_index(col, 0)
}

/// The top cell of every column: a column is playable iff its top cell is empty.
pub(crate) const TOP_ROW: u64 = BOTTOM << (HEIGHT - 1);

/// The column of a cell bit (one bit set).
pub(crate) const fn column_of(cell: u64) -> usize {
    cell.trailing_zeros() as usize / STRIDE
}

/// Whether `stones` contain four in a row in any direction.
pub(crate) fn has_four(stones: u64) -> bool {
    // Shifts: vertical 1, horizontal STRIDE, the two diagonals STRIDE - 1 and STRIDE + 1.
    [1, STRIDE, STRIDE - 1, STRIDE + 1].into_iter().any(|d| {
        let pairs = stones & (stones >> d);
        pairs & (pairs >> (2 * d)) != 0
    })
}

/// The empty cells that would complete four in a row for `stones` (wherever they are, playable
/// now or not), given all stones `mask`.
pub(crate) fn winning_cells(stones: u64, mask: u64) -> u64 {
    // Vertical: only the cell on top of three stones.
    let mut spots = (stones << 1) & (stones << 2) & (stones << 3);
    for d in [STRIDE, STRIDE - 1, STRIDE + 1] {
        // The missing stone may be any of the four positions in the line.
        let up = (stones << d) & (stones << (2 * d));
        spots |= up & (stones << (3 * d));
        spots |= up & (stones >> d);
        let down = (stones >> d) & (stones >> (2 * d));
        spots |= down & (stones << d);
        spots |= down & (stones >> (3 * d));
    }
    spots & (BOARD ^ mask)
}

/// The key (see [`Bitboard::key`]) shared by a position and its mirror image, the smaller of
/// their keys, and whether it is the mirror image's.
pub(crate) fn symmetric_key(key: u64) -> (u64, bool) {
    // Swap columns 0 and 6, 1 and 5, 2 and 4 (7 bits each); column 3 stays.
    let col = |c: usize| 0x7f << (c * STRIDE);
    let mut mirror = key & col(3);
    for c in 0..3 {
        let shift = (6 - 2 * c) * STRIDE;
        mirror |= (key & col(c)) << shift | (key >> shift) & col(c);
    }
    if mirror < key {
        (mirror, true)
    } else {
        (key, false)
    }
}

/// A position: the side to move's stones, all stones and the number of plies played.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub(crate) struct Bitboard {
    /// Stones of the side to move.
    pub current: u64,
    /// All stones.
    pub mask: u64,
    /// Plies played.
    pub moves: u32,
}

impl Bitboard {
    /// Stones of the side that just moved.
    pub fn opponent(&self) -> u64 {
        self.current ^ self.mask
    }

    /// Whether `col` has an empty cell.
    pub fn can_play(&self, col: usize) -> bool {
        self.mask & top_cell(col) == 0
    }

    /// The cell a stone dropped into `col` lands on (0 if the column is full).
    pub fn drop_cell(&self, col: usize) -> u64 {
        (self.mask + bottom_cell(col)) & column_mask(col)
    }

    /// Plays the stone `cell` (a playable cell) for the side to move, which then changes.
    pub fn play(&mut self, cell: u64) {
        self.current ^= self.mask;
        self.mask |= cell;
        self.moves += 1;
    }

    /// A unique 49-bit key of the position: per column, the mover's stones plus a marker bit just
    /// above the stack. The side to move follows from the stone count.
    pub fn key(&self) -> u64 {
        self.current + self.mask + BOTTOM
    }

    /// The key of the position after playing `cell`.
    pub fn child_key(&self, cell: u64) -> u64 {
        (self.current ^ self.mask) + (self.mask | cell) + BOTTOM
    }

    /// The playable cell of every non-full column.
    pub fn playable(&self) -> u64 {
        (self.mask + BOTTOM) & BOARD
    }

    /// Whether the side to move can win with its next stone.
    pub fn can_win_next(&self) -> bool {
        winning_cells(self.current, self.mask) & self.playable() != 0
    }

    /// Whether dropping a stone into `col` wins at once.
    pub fn is_winning_move(&self, col: usize) -> bool {
        winning_cells(self.current, self.mask) & self.playable() & column_mask(col) != 0
    }

    /// Playable cells after which the opponent cannot win at once. Assumes the side to move cannot
    /// win at once. Empty when every move loses immediately.
    pub fn non_losing_moves(&self) -> u64 {
        let mut moves = self.playable();
        let threats = winning_cells(self.opponent(), self.mask);
        let forced = moves & threats;
        if forced != 0 {
            if forced & (forced - 1) != 0 {
                return 0; // two immediate threats: nothing blocks both
            }
            moves = forced;
        }
        // Never play just below a cell where the opponent would complete four.
        moves & !(threats >> 1)
    }

    /// Bounds on the score of the side to move, each -1, 0 or 1, that follow from a player
    /// answering every move right on top of it ("follow-up"; for the second player this is
    /// Victor Allis' claimeven). The follower then gets every other empty cell of each column,
    /// which needs each column to have an even number of empty cells when the other player is to
    /// move (the follower's last move may fill the top cell of a column only at the very end).
    /// Assumes the side to move cannot win at once. `(floor, ceiling)`.
    pub fn follow_up_bounds(&self) -> (Option<i32>, Option<i32>) {
        let empty = BOARD & !self.mask;
        // The playable cell of a column of odd height is in an even row.
        let odd_columns = self.playable() & EVEN_ROWS;
        let first_to_move = self.moves.is_multiple_of(2);
        let (first, second) = if first_to_move {
            (self.current, self.opponent())
        } else {
            (self.opponent(), self.current)
        };
        // Under the second player's claimeven the first gets the odd rows, the second the even.
        let first_claims = first | (empty & ODD_ROWS);
        let second_claims = second | (empty & EVEN_ROWS);
        if first_to_move {
            if odd_columns != 0 || has_four(first_claims) {
                return (None, None);
            }
            return (None, Some(if has_four(second_claims) { -1 } else { 0 }));
        }
        if odd_columns.count_ones() != 1 {
            return (None, None);
        }
        // The second player evens the odd column, then plays claimeven.
        if !has_four(first_claims) {
            return (Some(if has_four(second_claims) { 1 } else { 0 }), None);
        }
        // Or the first follows up everywhere: in the odd column it gets the odd rows, so it wins
        // there at the latest, before anything spoils the strategy, with a threat of its own in
        // them, unless the second wins sooner on its cells.
        let column = column_mask(column_of(odd_columns));
        let first_gets = empty & ((EVEN_ROWS & !column) | (ODD_ROWS & column));
        let threat = winning_cells(first, self.mask) & first_gets & column;
        if threat != 0 && !has_four(second | (empty & !first_gets)) {
            return (None, Some(-1));
        }
        (None, None)
    }

    /// Move-ordering score of playing `cell`: how many winning cells the mover then has.
    pub fn move_score(&self, cell: u64) -> u32 {
        winning_cells(self.current | cell, self.mask).count_ones()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bitboard after `moves` (columns 0-6).
    fn board(moves: &[usize]) -> Bitboard {
        let mut board = Bitboard::default();
        for &col in moves {
            board.play(board.drop_cell(col));
        }
        board
    }

    #[test]
    fn mirror_images_share_their_symmetric_key() {
        let moves = [3, 0, 1, 1, 6, 5, 5, 2];
        let mirrored: Vec<usize> = moves.iter().map(|&c| WIDTH - 1 - c).collect();
        let (a, b) = (board(&moves).key(), board(&mirrored).key());
        assert_ne!(a, b);
        let (ka, ma) = symmetric_key(a);
        let (kb, mb) = symmetric_key(b);
        assert_eq!(ka, kb);
        assert_eq!(ka, a.min(b));
        assert_ne!(ma, mb);
        // A symmetric position is its own mirror image.
        assert_eq!(
            symmetric_key(board(&[3, 3, 2, 4]).key()),
            (board(&[3, 3, 2, 4]).key(), false)
        );
    }
}
