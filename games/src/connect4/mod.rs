//! Connect-four on the standard 7-column, 6-row board, and a perfect solver for it.
//!
//! Actions are columns, `0` the leftmost; their notation is Pascal Pons' `1`..`7`. The first
//! player (`X`) wins by completing four in a row, column or diagonal before the second (`O`);
//! a full board without one is a draw.

mod board;
pub mod book;
pub mod book_build;
mod display;
mod move_order;
mod notation;
mod oracle;
mod outcome;
pub mod pons;
mod solver;
mod table;
mod zobrist;

use rand::Rng;
use rzero_engine::{Action, Game, NotationError, Player, Shape, Status, Symmetry};
use serde::{Deserialize, Serialize};

use board::{Bitboard, CELLS, HEIGHT, TOP_ROW, WIDTH, bit_index, column_of, has_four};
pub use outcome::Outcome;
pub use solver::Solver;

/// Connect-four has a single variant: the configuration is empty.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, Serialize, Deserialize)]
pub struct Connect4Config {}

/// A connect-four position with the side to move, its status and its Zobrist hash.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Connect4 {
    board: Bitboard,
    status: Status,
    hash: u64,
    config: Connect4Config,
}

impl Connect4 {
    /// A unique 49-bit identifier of the position (Pons' key): two positions share it iff they
    /// have the same stones. Unlike [`Game::hash`] it never collides.
    pub fn key(&self) -> u64 {
        self.board.key()
    }

    /// The bitboard, for the solver.
    pub(crate) fn board(&self) -> &Bitboard {
        &self.board
    }

    /// Writes one plane per side, the side to move first, into `out[..2 * CELLS]`.
    fn encode_planes(&self, out: &mut [f32]) {
        let (mine, theirs) = (self.board.current, self.board.opponent());
        for row in 0..HEIGHT {
            for col in 0..WIDTH {
                let bit = 1 << bit_index(col, row);
                let cell = row * WIDTH + col;
                out[cell] = f32::from(u8::from(mine & bit != 0));
                out[CELLS + cell] = f32::from(u8::from(theirs & bit != 0));
            }
        }
    }
}

impl Default for Connect4 {
    fn default() -> Self {
        Connect4::new(Connect4Config::default())
    }
}

impl Game for Connect4 {
    type Config = Connect4Config;

    const NAME: &'static str = "connect4";

    fn new(config: Connect4Config) -> Self {
        Connect4 {
            board: Bitboard::default(),
            status: Status::Ongoing,
            hash: 0,
            config,
        }
    }

    fn config(&self) -> &Connect4Config {
        &self.config
    }

    fn num_actions(&self) -> usize {
        WIDTH
    }

    fn shape(&self) -> Shape {
        Shape {
            planes: 2,
            height: HEIGHT,
            width: WIDTH,
        }
    }

    fn to_move(&self) -> Player {
        if self.board.moves.is_multiple_of(2) {
            Player::First
        } else {
            Player::Second
        }
    }

    fn ply(&self) -> usize {
        self.board.moves as usize
    }

    fn status(&self) -> Status {
        self.status
    }

    fn legal_actions(&self, out: &mut Vec<Action>) {
        out.clear();
        if !self.status.is_over() {
            out.extend((0..WIDTH).filter(|&col| self.board.can_play(col)));
        }
    }

    fn is_legal(&self, action: Action) -> bool {
        action < WIDTH && !self.status.is_over() && self.board.can_play(action)
    }

    fn play(&mut self, action: Action) {
        debug_assert!(
            self.is_legal(action),
            "illegal connect-four action {action}"
        );
        let mover = self.to_move();
        let cell = self.board.drop_cell(action);
        self.hash ^= zobrist::stone(mover, cell) ^ zobrist::SIDE_TO_MOVE;
        let stones = self.board.current | cell;
        self.board.play(cell);
        if has_four(stones) {
            self.status = Status::Won(mover);
        } else if self.board.moves as usize == CELLS {
            self.status = Status::Draw;
        }
    }

    fn random_action<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        _buf: &mut Vec<Action>,
    ) -> Option<Action> {
        if self.status.is_over() {
            return None;
        }
        // The empty top cells are the playable columns; skip to the k-th of them.
        let mut free = !self.board.mask & TOP_ROW;
        for _ in 0..rng.random_range(0..free.count_ones()) {
            free &= free - 1;
        }
        Some(column_of(free))
    }

    fn encode(&self, out: &mut [f32]) {
        self.encode_planes(out);
    }

    fn symmetries(&self) -> Vec<Symmetry> {
        vec![
            Symmetry::identity(CELLS, WIDTH),
            Symmetry::mirror_columns(HEIGHT, WIDTH),
        ]
    }

    fn action_name(&self, action: Action) -> String {
        notation::column_name(action)
    }

    fn parse_action(&self, text: &str) -> Result<Action, NotationError> {
        notation::parse_column(text)
    }

    fn hash(&self) -> u64 {
        self.hash
    }
}
