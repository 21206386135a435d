//! The configuration of a Go game and its validation.

use std::fmt;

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

    /// Why these inputs are unusable, if they are: one line.
    pub fn check(&self) -> Result<(), String> {
        if !(self.komi_spread.is_finite() && self.komi_spread >= 0.0) {
            return Err(format!(
                "inputs.komi_spread {} is not a number >= 0",
                self.komi_spread
            ));
        }
        if self.komi_spread > 0.0 && !self.komi {
            return Err(
                "inputs.komi_spread needs inputs.komi: a network that cannot see komi \
                        cannot learn several"
                    .into(),
            );
        }
        Ok(())
    }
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

/// Why a [`GoConfig`] is unusable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GoConfigError(pub String);

impl fmt::Display for GoConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid Go configuration: {}", self.0)
    }
}

impl std::error::Error for GoConfigError {}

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
        let bad = |msg: String| Err(GoConfigError(msg));
        if !(MIN_SIZE..=MAX_SIZE).contains(&self.size) {
            return bad(format!(
                "size {} is not in {MIN_SIZE}..={MAX_SIZE}",
                self.size
            ));
        }
        if !self.komi.is_finite() {
            return bad(format!("komi {} is not a finite number", self.komi));
        }
        if self.max_plies == Some(0) {
            return bad("max_plies must be at least 1".into());
        }
        if !(1..=MAX_HISTORY).contains(&self.history) {
            return bad(format!(
                "history {} is not in 1..={MAX_HISTORY}",
                self.history
            ));
        }
        self.inputs.check().map_err(GoConfigError)
    }

    /// The ply cap in force: `max_plies`, or `3 * size * size` when it is `None`.
    pub fn ply_limit(&self) -> usize {
        self.max_plies.unwrap_or(3 * self.size * self.size)
    }
}
