//! Tic-tac-toe on two 9-bit bitboards.
//!
//! Cell (action) index = row * 3 + col, row 0 at the bottom, so `a1` = 0 and `c3` = 8, the same
//! orientation as Go coordinates. X moves first.

use std::fmt;

use rand::Rng;
use rzero_engine::minimax::{Minimax, reachable};
use rzero_engine::oracle::{EvalSample, Judge, Oracle, OracleError, unknown_set};
use rzero_engine::{Action, Game, NotationError, Player, Shape, Status, Symmetry};
use serde::{Deserialize, Serialize};

/// Tic-tac-toe has no variants; the config exists for the [`Game`] interface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TicTacToeConfig {}

/// The eight lines of three, as cell masks.
const LINES: [u16; 8] = [
    0b000_000_111,
    0b000_111_000,
    0b111_000_000,
    0b001_001_001,
    0b010_010_010,
    0b100_100_100,
    0b100_010_001,
    0b001_010_100,
];
const FULL: u16 = 0b111_111_111;

/// Zobrist keys: 9 cells x 2 players, then the side-to-move key.
const ZOBRIST: [u64; 19] = rzero_engine::zobrist::keys(0x7474_7f00);

/// A tic-tac-toe position.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct TicTacToe {
    /// Stones of each player (index 0 = X).
    stones: [u16; 2],
    config: TicTacToeConfig,
}

impl TicTacToe {
    /// Plays a sequence of moves in notation separated by spaces or commas, e.g. `"b2 a1 c3"`.
    pub fn from_moves(moves: &str) -> Result<TicTacToe, NotationError> {
        let mut game = TicTacToe::default();
        for word in moves.split([' ', ',']).filter(|w| !w.is_empty()) {
            let action = rzero_engine::parse_legal(&game, word)?;
            game.play(action);
        }
        Ok(game)
    }

    /// The mark on a cell: `Some(First)` for X, `Some(Second)` for O.
    pub fn cell(&self, index: usize) -> Option<Player> {
        let bit = 1u16 << index;
        if self.stones[0] & bit != 0 {
            Some(Player::First)
        } else if self.stones[1] & bit != 0 {
            Some(Player::Second)
        } else {
            None
        }
    }

    fn occupied(&self) -> u16 {
        self.stones[0] | self.stones[1]
    }

    fn has_line(stones: u16) -> bool {
        LINES.iter().any(|&line| line & !stones == 0)
    }
}

impl Game for TicTacToe {
    type Config = TicTacToeConfig;
    const NAME: &'static str = "tictactoe";

    fn new(config: TicTacToeConfig) -> Self {
        TicTacToe {
            stones: [0, 0],
            config,
        }
    }

    fn config(&self) -> &TicTacToeConfig {
        &self.config
    }

    fn num_actions(&self) -> usize {
        9
    }

    fn shape(&self) -> Shape {
        Shape {
            planes: 2,
            height: 3,
            width: 3,
        }
    }

    fn to_move(&self) -> Player {
        if self.ply().is_multiple_of(2) {
            Player::First
        } else {
            Player::Second
        }
    }

    fn ply(&self) -> usize {
        self.occupied().count_ones() as usize
    }

    fn status(&self) -> Status {
        // Only the player who just moved can have completed a line.
        let last = self.to_move().other();
        if Self::has_line(self.stones[last.index()]) {
            Status::Won(last)
        } else if self.occupied() == FULL {
            Status::Draw
        } else {
            Status::Ongoing
        }
    }

    fn legal_actions(&self, out: &mut Vec<Action>) {
        out.clear();
        if self.status().is_over() {
            return;
        }
        let mut free = !self.occupied() & FULL;
        while free != 0 {
            out.push(free.trailing_zeros() as Action);
            free &= free - 1;
        }
    }

    fn is_legal(&self, action: Action) -> bool {
        action < 9 && self.occupied() & (1 << action) == 0 && !self.status().is_over()
    }

    fn play(&mut self, action: Action) {
        debug_assert!(self.is_legal(action), "illegal tic-tac-toe move {action}");
        self.stones[self.to_move().index()] |= 1 << action;
    }

    fn random_action<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        _buf: &mut Vec<Action>,
    ) -> Option<Action> {
        if self.status().is_over() {
            return None;
        }
        // Pick the k-th free cell directly from the bitmask.
        let mut free = !self.occupied() & FULL;
        for _ in 0..rng.random_range(0..free.count_ones()) {
            free &= free - 1;
        }
        Some(free.trailing_zeros() as Action)
    }

    fn encode(&self, out: &mut [f32]) {
        let me = self.to_move().index();
        let (own, other) = (self.stones[me], self.stones[1 - me]);
        for i in 0..9 {
            out[i] = f32::from((own >> i) & 1);
            out[9 + i] = f32::from((other >> i) & 1);
        }
    }

    fn symmetries(&self) -> Vec<Symmetry> {
        Symmetry::dihedral(3, 9)
    }

    fn action_name(&self, action: Action) -> String {
        let col = (b'a' + (action % 3) as u8) as char;
        format!("{col}{}", action / 3 + 1)
    }

    fn parse_action(&self, text: &str) -> Result<Action, NotationError> {
        let t = text.trim().to_ascii_lowercase();
        match *t.as_bytes() {
            [c @ b'a'..=b'c', r @ b'1'..=b'3'] => Ok(((r - b'1') * 3 + (c - b'a')) as Action),
            [] => Err(NotationError("empty move: expected a cell a1..c3".into())),
            _ => Err(NotationError(format!(
                "bad tic-tac-toe move '{}': expected a column a-c and a row 1-3, like b2",
                text.trim()
            ))),
        }
    }

    fn hash(&self) -> u64 {
        let mut h = 0;
        for (p, &stones) in self.stones.iter().enumerate() {
            let mut s = stones;
            while s != 0 {
                h ^= ZOBRIST[p * 9 + s.trailing_zeros() as usize];
                s &= s - 1;
            }
        }
        if self.to_move() == Player::Second {
            h ^= ZOBRIST[18];
        }
        h
    }
}

impl fmt::Display for TicTacToe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for row in (0..3).rev() {
            write!(f, "{} ", row + 1)?;
            for col in 0..3 {
                let mark = match self.cell(row * 3 + col) {
                    Some(Player::First) => 'X',
                    Some(Player::Second) => 'O',
                    None => '.',
                };
                write!(f, " {mark}")?;
            }
            writeln!(f)?;
        }
        writeln!(f, "   a b c")
    }
}

/// Tic-tac-toe is solved outright: its one set, `all`, is every reachable non-terminal position
/// (4,520), judged by minimax.
impl Oracle for TicTacToe {
    const SETS: &'static [&'static str] = &["all"];
    const EVAL_SAMPLE: Option<EvalSample> = Some(EvalSample {
        set: "all",
        positions: usize::MAX,
    });

    fn set_positions(name: &str) -> Result<Vec<TicTacToe>, OracleError> {
        match name {
            "all" => Ok(reachable(&TicTacToe::default())),
            _ => Err(unknown_set::<TicTacToe>(name)),
        }
    }

    fn judge() -> Option<Box<dyn Judge<TicTacToe>>> {
        Some(Box::new(Minimax::<TicTacToe>::new()))
    }
}
