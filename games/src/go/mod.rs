//! Go on square boards from 2x2 to 19x19: captures, no suicide, simple ko and (optionally)
//! positional superko, the game ends after two passes in a row or at a ply cap, Tromp-Taylor area
//! scoring with komi.
//!
//! Actions are `row * size + col` with row 0 the bottom edge (GTP rank 1) and col 0 column `A`;
//! pass is `size * size`.
//!
//! Modules: `board` (stones, chains with pseudo-liberties, captures, the stone hash), `history`
//! (earlier positions for superko, recent boards for the encoding), `score` (Tromp-Taylor area),
//! `eyes` (true eyes, which a player should not fill), `final_status` (dead stones, seki and the
//! score by Monte Carlo ownership),
//! `notation` (GTP vertices), `encode` (network planes), `game` (the [`Game`] implementation),
//! `display` (the text board), `config`, `geometry` and `zobrist`.

mod board;
mod config;
mod display;
mod encode;
mod eyes;
mod final_status;
mod game;
mod geometry;
mod history;
mod notation;
mod score;
mod zobrist;

use rzero_engine::oracle::Oracle;
use rzero_engine::{Action, Game, Player, Status};

use board::{BLACK, Board, EMPTY, NONE, WHITE};
pub use config::{GoConfig, GoConfigError, GoInputs, InputsError, MAX_HISTORY, MAX_SIZE, MIN_SIZE};
pub use final_status::{FinalStatus, PLAYOUTS};
use history::{PastBoards, Positions};

/// A Go position together with everything the rules need from its past.
pub struct Go {
    config: GoConfig,
    board: Board,
    to_move: Player,
    ply: usize,
    passes: usize,
    /// The point the side to move may not take back because of simple ko, or `NONE`.
    ko: u16,
    /// `config.ply_limit()`, cached.
    limit: usize,
    /// Decided when the game ends, so `status` stays cheap.
    outcome: Status,
    /// Stone hashes of every position so far (kept only with superko on).
    positions: Positions,
    /// The boards of the last `history - 1` plies, for the encoding.
    past: PastBoards,
}

impl Go {
    /// The initial position of `config`, or why the configuration is unusable.
    pub fn try_new(config: GoConfig) -> Result<Go, GoConfigError> {
        config.validate()?;
        let board = Board::new(config.size);
        let limit = config.ply_limit();
        // Room for the positions of a game of the default length; longer games just reallocate.
        let expected = limit.min(3 * config.size * config.size) + 1;
        let mut positions = Positions::new(if config.superko { expected } else { 0 });
        if config.superko {
            positions.insert(board.hash());
        }
        let past = PastBoards::new(config.history - 1, board.bits().len());
        Ok(Go {
            config,
            board,
            to_move: Player::First,
            ply: 0,
            passes: 0,
            ko: NONE,
            limit,
            outcome: Status::Ongoing,
            positions,
            past,
        })
    }

    /// The board side length.
    pub fn size(&self) -> usize {
        self.board.size()
    }

    /// The pass action, `size * size`.
    pub fn pass_action(&self) -> Action {
        self.size() * self.size()
    }

    /// Tromp-Taylor area (black, white): stones plus empty regions bordered by that colour only.
    pub fn area_score(&self) -> (u32, u32) {
        score::area(&self.board)
    }

    /// Black's area minus White's minus komi, for the board as it stands.
    pub fn score(&self) -> f32 {
        let (black, white) = self.area_score();
        black as f32 - white as f32 - self.config.komi
    }

    /// Cumulative stones captured by Black and by White.
    pub fn captures(&self) -> [u32; 2] {
        self.board.captures()
    }

    /// The board as `size * size` characters in action order: `.` empty, `X` Black, `O` White.
    pub fn board_string(&self) -> String {
        (0..self.pass_action())
            .map(|a| match self.stone_at(a) {
                None => '.',
                Some(Player::First) => 'X',
                Some(Player::Second) => 'O',
            })
            .collect()
    }

    /// The stone on the point of action `a < size * size`, if any.
    pub fn stone_at(&self, a: Action) -> Option<Player> {
        match self.board.colour(self.board.point(a)) {
            BLACK => Some(Player::First),
            WHITE => Some(Player::Second),
            _ => None,
        }
    }

    /// Whether `action` puts a stone of the side to move into one of its own true eyes (the
    /// usual diagonal rule, see `eyes`): a move a player should make only when all others lose.
    pub fn fills_own_eye(&self, action: Action) -> bool {
        action < self.pass_action()
            && eyes::is_true_eye(&self.board, self.board.point(action), self.colour())
    }

    /// How many of the last plies were passes (2 ends the game).
    pub fn passes_in_a_row(&self) -> usize {
        self.passes
    }

    /// The point the side to move may not play now because of simple ko, if any.
    pub fn ko_point(&self) -> Option<Action> {
        (self.ko != NONE).then(|| self.board.action(self.ko as usize))
    }

    /// The board colour of the side to move.
    fn colour(&self) -> u8 {
        self.to_move.index() as u8 + 1
    }

    /// Whether the side to move may place a stone on the padded point `p` (game not over).
    #[inline]
    fn is_legal_point(&self, p: usize) -> bool {
        if self.board.colour(p) != EMPTY || p == self.ko as usize {
            return false;
        }
        let colour = self.colour();
        let probe = self.board.probe(p, colour);
        probe.legal
            && !(self.config.superko
                && self
                    .positions
                    .contains(self.board.hash_after(p, colour, &probe)))
    }

    /// Plays a legal action and ends the game if that was the second pass or the last ply allowed.
    fn play_action(&mut self, action: Action) {
        self.past.push(self.board.bits());
        if action == self.pass_action() {
            self.passes += 1;
            self.ko = NONE;
        } else {
            self.passes = 0;
            self.ko = self.board.play(self.board.point(action), self.colour());
            if self.config.superko {
                self.positions.insert(self.board.hash());
            }
        }
        self.ply += 1;
        self.to_move = self.to_move.other();
        if self.passes >= 2 || self.ply >= self.limit {
            self.outcome = self.final_status();
        }
    }

    /// The result of scoring the board as it stands.
    fn final_status(&self) -> Status {
        let score = self.score();
        if score > 0.0 {
            Status::Won(Player::First)
        } else if score < 0.0 {
            Status::Won(Player::Second)
        } else {
            Status::Draw
        }
    }
}

impl Default for Go {
    /// The initial position of [`GoConfig::default`] (9x9, komi 7.5, superko).
    fn default() -> Self {
        Go::new(GoConfig::default())
    }
}

impl Clone for Go {
    fn clone(&self) -> Self {
        Go {
            board: self.board.clone(),
            positions: self.positions.clone(),
            past: self.past.clone(),
            ..*self
        }
    }

    fn clone_from(&mut self, src: &Self) {
        self.config = src.config;
        self.board.clone_from(&src.board);
        self.to_move = src.to_move;
        self.ply = src.ply;
        self.passes = src.passes;
        self.ko = src.ko;
        self.limit = src.limit;
        self.outcome = src.outcome;
        self.positions.clone_from(&src.positions);
        self.past.clone_from(&src.past);
    }
}

/// Go has no solved positions or perfect judge (at these sizes neither is known).
impl Oracle for Go {}
