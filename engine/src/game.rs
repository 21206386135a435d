//! The two-player game interface that search, training and play are generic over.
//!
//! A game is its state: a cheap `Clone` value that knows its configuration, whose turn it is, which
//! actions are legal and how it ends. Actions are indices into a fixed action space, so a policy and
//! visit counts are plain vectors of length [`Game::num_actions`].

use std::fmt;

use rand::Rng;
use serde::{Serialize, de::DeserializeOwned};

use crate::symmetry::Symmetry;

/// An action: an index in `0..num_actions()`.
pub type Action = usize;

/// One of the two sides. `First` moves first (X, Black, the first connect-four player).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, serde::Serialize, serde::Deserialize)]
pub enum Player {
    First,
    Second,
}

impl Player {
    /// The opponent.
    pub fn other(self) -> Player {
        match self {
            Player::First => Player::Second,
            Player::Second => Player::First,
        }
    }

    /// 1 for `First`, -1 for `Second`: turns a quantity for the first player into one for this
    /// player and back (outcomes, scores, ownership).
    pub fn sign(self) -> i8 {
        match self {
            Player::First => 1,
            Player::Second => -1,
        }
    }

    /// 0 for `First`, 1 for `Second`: an index for per-player arrays.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Where a game stands.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Status {
    Ongoing,
    Won(Player),
    Draw,
}

impl Status {
    /// Whether the game has ended.
    pub fn is_over(self) -> bool {
        self != Status::Ongoing
    }

    /// The outcome for `player`: +1 win, 0 draw, -1 loss; `None` while the game goes on.
    pub fn value_for(self, player: Player) -> Option<f32> {
        match self {
            Status::Ongoing => None,
            Status::Draw => Some(0.0),
            Status::Won(w) if w == player => Some(1.0),
            Status::Won(_) => Some(-1.0),
        }
    }
}

/// The shape of a game's network input: `planes` feature planes of `height` x `width`.
#[derive(Clone, Copy, PartialEq, Eq, Debug, serde::Serialize, serde::Deserialize)]
pub struct Shape {
    pub planes: usize,
    pub height: usize,
    pub width: usize,
}

impl Shape {
    /// Cells in one plane.
    pub fn cells(&self) -> usize {
        self.height * self.width
    }

    /// Floats in one encoded position.
    pub fn len(&self) -> usize {
        self.planes * self.cells()
    }

    /// Whether the encoding is empty (never, for a real game).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A move written by a person or an external engine that does not parse, or is not legal here.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[error("{0}")]
pub struct NotationError(pub String);

/// A deterministic, perfect-information, two-player, zero-sum game.
///
/// Implementations keep `play` and `legal_actions` allocation-free in the steady state: the search
/// calls them millions of times a second. `clone_from` should reuse buffers for the same reason.
pub trait Game: Clone + Send + Sync + fmt::Display + fmt::Debug + 'static {
    /// Everything that defines a variant of the game (board size, komi, ...). Stored with
    /// checkpoints, so a model made for one configuration is refused by another (see
    /// [`Game::network_key`]).
    type Config: Clone
        + fmt::Debug
        + PartialEq
        + Default
        + Send
        + Sync
        + Serialize
        + DeserializeOwned
        + 'static;

    /// Short lowercase name used on the command line and in checkpoints: `tictactoe`, `connect4`, `go`.
    const NAME: &'static str;

    /// The initial position of the configured game.
    fn new(config: Self::Config) -> Self;

    /// The configuration this state was created with.
    fn config(&self) -> &Self::Config;

    /// Size of the action space; fixed for a configuration.
    fn num_actions(&self) -> usize;

    /// Shape of [`Game::encode`]'s output; fixed for a configuration.
    fn shape(&self) -> Shape;

    /// The side to move.
    fn to_move(&self) -> Player;

    /// Plies (moves, passes included) played since the initial position.
    fn ply(&self) -> usize;

    /// Whether the game is over and how.
    fn status(&self) -> Status;

    /// Clears `out` and writes the legal actions into it, in increasing order.
    /// Empty exactly when the game is over.
    fn legal_actions(&self, out: &mut Vec<Action>);

    /// Whether `action` is legal now. `false` for out-of-range actions and finished games.
    fn is_legal(&self, action: Action) -> bool;

    /// Plays a legal action. Playing an illegal one is a logic error (checked in debug builds).
    fn play(&mut self, action: Action);

    /// A uniformly random legal action, `None` when the game is over. `buf` is scratch space.
    /// Games override this when they can sample faster than listing every legal action.
    fn random_action<R: Rng + ?Sized>(&self, rng: &mut R, buf: &mut Vec<Action>) -> Option<Action> {
        self.legal_actions(buf);
        if buf.is_empty() {
            None
        } else {
            Some(buf[rng.random_range(0..buf.len())])
        }
    }

    /// Writes the network input, from the point of view of the side to move, into
    /// `out[..self.shape().len()]`, laid out as (planes, height, width).
    fn encode(&self, out: &mut [f32]);

    /// The part of a configuration a network depends on: a checkpoint is refused by a
    /// configuration whose key differs from its own. The whole configuration by default; a game
    /// whose network reads a setting as an input (Go's komi) leaves that setting out.
    fn network_key(config: &Self::Config) -> Self::Config {
        config.clone()
    }

    /// This position as a network trained under `trained` reads it: the rules (board, komi)
    /// stay this game's, the input settings (the planes [`Game::encode`] writes) become
    /// `trained`'s, so a player encodes with its own network's inputs whatever the match's
    /// configuration. The position itself by default, and wherever the two cannot be combined
    /// (the checkpoint check then names the difference).
    fn for_network(&self, trained: &Self::Config) -> Self {
        let _ = trained;
        self.clone()
    }

    /// Who owns each cell at the end of this finished game, the ownership head's target: +1 the
    /// first player, -1 the second, 0 neither, in cell order (`row * width + col`). `None`, the
    /// default, for games without territory.
    fn final_ownership(&self) -> Option<Vec<i8>> {
        None
    }

    /// The final score margin of this finished game for the first player, the score head's
    /// target (Go: Black's area minus White's, minus komi). `None`, the default, for games not
    /// scored in points.
    fn final_score(&self) -> Option<f32> {
        None
    }

    /// The start of one self-play game from this position: the position itself unless the
    /// configuration asks self-play to vary something (Go's komi). Draws from `rng` only then,
    /// so runs that vary nothing keep the random stream they had.
    fn selfplay_start<R: Rng + ?Sized>(&self, rng: &mut R) -> Self {
        let _ = rng;
        self.clone()
    }

    /// The board symmetries the game really has; the first is the identity. Each maps encoded
    /// planes and action vectors consistently. Compute once and keep: this allocates.
    fn symmetries(&self) -> Vec<Symmetry>;

    /// Human notation of an action (`b2`, `4`, `D5`, `pass`).
    fn action_name(&self, action: Action) -> String;

    /// Parses human notation into an action of this configuration. Checks the syntax and the
    /// range only; legality is [`Game::is_legal`]'s business (see [`parse_legal`]).
    fn parse_action(&self, text: &str) -> Result<Action, NotationError>;

    /// A 64-bit Zobrist hash of the position and the side to move.
    fn hash(&self) -> u64;
}

/// Parses `text` and checks that the move is legal now, with a message fit for a person.
pub fn parse_legal<G: Game>(game: &G, text: &str) -> Result<Action, NotationError> {
    if game.status().is_over() {
        return Err(NotationError("the game is over".into()));
    }
    let action = game.parse_action(text)?;
    if game.is_legal(action) {
        Ok(action)
    } else {
        Err(NotationError(format!("illegal move: {}", text.trim())))
    }
}

/// Writes a mask of the legal actions: `mask[a]` is true iff `a` is legal. `buf` is scratch space.
pub fn legal_mask<G: Game>(game: &G, mask: &mut [bool], buf: &mut Vec<Action>) {
    mask.fill(false);
    game.legal_actions(buf);
    for &a in buf.iter() {
        mask[a] = true;
    }
}
