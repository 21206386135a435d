//! The configuration of a Go game and its validation.

use serde::{Deserialize, Serialize};

/// The smallest board accepted.
pub const MIN_SIZE: usize = 2;
/// The largest board accepted.
pub const MAX_SIZE: usize = 19;
/// The deepest encoding history accepted.
pub const MAX_HISTORY: usize = 64;

/// Everything that defines a variant of Go.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GoConfig {
    /// Board side length, `2..=19`. Default 9.
    pub size: usize,
    /// Points given to White at the end (area scoring). Default 7.5; an integer komi allows draws.
    pub komi: f32,
    /// Positional superko: a move may not recreate any earlier board (stones only, side to move
    /// ignored). When false only simple ko applies. Default true.
    pub superko: bool,
    /// Plies after which the game is scored as it stands; `None` means `3 * size * size`.
    pub max_plies: Option<usize>,
    /// Positions (current one included) in the network encoding, `1..=64`. Default 8.
    pub history: usize,
    /// The network's extra inputs beyond the stones; none by default.
    #[serde(skip_serializing_if = "GoInputs::is_plain")]
    pub inputs: GoInputs,
}

/// KataGo's extra network inputs, each a switch so its effect can be measured. Off by default,
/// and then left out of the serialized form, so configurations (and checkpoints) written before
/// these existed read and hash as they did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GoInputs {
    /// A plane holding the komi the side to move receives (negative for Black), divided by the
    /// board side. The network then plays every komi of its board size, and checkpoints are not
    /// tied to one komi.
    pub komi: bool,
    /// Six planes: the mover's stones in chains of 1, 2 and 3 or more liberties, then the
    /// opponent's.
    pub liberties: bool,
    /// Self-play draws each game's komi from `komi ± komi_spread`, in steps of 0.5, so the
    /// value is learnt at every komi near the fair one. Needs `komi`. Default 0.
    pub komi_spread: f32,
}

impl GoInputs {
    /// Whether no extra input is on (the AlphaGo Zero encoding).
    pub fn is_plain(&self) -> bool {
        *self == GoInputs::default()
    }

    /// Why these inputs are unusable, if they are.
    pub fn check(&self) -> Result<(), InputsError> {
        if !(self.komi_spread.is_finite() && self.komi_spread >= 0.0) {
            return Err(InputsError::KomiSpread(self.komi_spread));
        }
        if self.komi_spread > 0.0 && !self.komi {
            return Err(InputsError::SpreadWithoutKomi);
        }
        Ok(())
    }
}

/// Why [`GoInputs`] are unusable; one line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InputsError {
    /// A spread that is negative or not a number.
    #[error("inputs.komi_spread {0} is not a number >= 0")]
    KomiSpread(f32),
    /// A spread of komi the network cannot see.
    #[error(
        "inputs.komi_spread needs inputs.komi: a network that cannot see komi cannot learn several"
    )]
    SpreadWithoutKomi,
}

impl Default for GoConfig {
    fn default() -> Self {
        GoConfig {
            size: 9,
            komi: 7.5,
            superko: true,
            max_plies: None,
            history: 8,
            inputs: GoInputs::default(),
        }
    }
}

/// Why a [`GoConfig`] is unusable; one line.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GoConfigError {
    /// A board size out of range.
    #[error("invalid Go configuration: size {0} is not in {MIN_SIZE}..={MAX_SIZE}")]
    Size(usize),
    /// A komi that is no number.
    #[error("invalid Go configuration: komi {0} is not a finite number")]
    Komi(f32),
    /// A ply cap of zero.
    #[error("invalid Go configuration: max_plies must be at least 1")]
    NoPlies,
    /// An encoding history out of range.
    #[error("invalid Go configuration: history {0} is not in 1..={MAX_HISTORY}")]
    History(usize),
    /// Unusable extra inputs.
    #[error("invalid Go configuration: {0}")]
    Inputs(#[from] InputsError),
}

impl GoConfig {
    /// The default configuration on an `size` x `size` board.
    pub fn with_size(size: usize) -> Self {
        GoConfig {
            size,
            ..GoConfig::default()
        }
    }

    /// Checks every field, with a one-line message for the first bad one.
    pub fn validate(&self) -> Result<(), GoConfigError> {
        if !(MIN_SIZE..=MAX_SIZE).contains(&self.size) {
            return Err(GoConfigError::Size(self.size));
        }
        if !self.komi.is_finite() {
            return Err(GoConfigError::Komi(self.komi));
        }
        if self.max_plies == Some(0) {
            return Err(GoConfigError::NoPlies);
        }
        if !(1..=MAX_HISTORY).contains(&self.history) {
            return Err(GoConfigError::History(self.history));
        }
        Ok(self.inputs.check()?)
    }

    /// The ply cap in force: `max_plies`, or `3 * size * size` when it is `None`.
    pub fn ply_limit(&self) -> usize {
        self.max_plies.unwrap_or(3 * self.size * self.size)
    }
}
