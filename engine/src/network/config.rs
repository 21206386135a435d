//! Network architecture: the tower and head sizes, and the input and output shapes a game fixes.

use serde::{Deserialize, Serialize};

use crate::game::{Game, Shape};

/// The sizes a user chooses: how deep and wide the residual tower is and how wide the heads are.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetSize {
    /// Residual blocks in the tower (each two 3x3 convolutions).
    pub blocks: usize,
    /// Channels of the stem and of every block.
    pub channels: usize,
    /// Channels of the policy head's 1x1 convolution.
    #[serde(default = "default_policy_channels")]
    pub policy_channels: usize,
    /// Channels of the value head's 1x1 convolution.
    #[serde(default = "default_value_channels")]
    pub value_channels: usize,
    /// Width of the value head's hidden linear layer.
    #[serde(default = "default_value_hidden")]
    pub value_hidden: usize,
    /// KataGo's ownership head: each cell's final owner from the mover's view (a 1x1
    /// convolution of the tower, then tanh), trained on the game's end. Games with territory
    /// only (Go); a training target that the search does not read (GTP analysis shows it).
    #[serde(default, skip_serializing_if = "is_false")]
    pub ownership: bool,
    /// A score head: the final score margin for the mover, over the board's cells (a linear
    /// layer on the value head's hidden units), trained on the game's end. Scored games only.
    #[serde(default, skip_serializing_if = "is_false")]
    pub score: bool,
    /// KataGo's global pooling, simplified: in every second residual block (the second, the
    /// fourth, ...) the first convolution's output is pooled over the board (each channel's mean
    /// and max), and a linear layer of those `2 x channels` values adds a bias per channel to
    /// every cell before the second convolution, so each cell sees the whole board at once.
    #[serde(default, skip_serializing_if = "is_false")]
    pub global_pooling: bool,
}

/// Left out of the serialized form when off, so architectures from before the auxiliary heads
/// read and hash as they did.
fn is_false(on: &bool) -> bool {
    !*on
}

fn default_policy_channels() -> usize {
    2
}

fn default_value_channels() -> usize {
    1
}

fn default_value_hidden() -> usize {
    64
}

impl NetSize {
    /// A tower of `blocks` x `channels` with the default heads (2 policy channels, 1 value
    /// channel, 64 hidden value units).
    pub fn new(blocks: usize, channels: usize) -> NetSize {
        NetSize {
            blocks,
            channels,
            policy_channels: default_policy_channels(),
            value_channels: default_value_channels(),
            value_hidden: default_value_hidden(),
            ownership: false,
            score: false,
            global_pooling: false,
        }
    }

    /// Whether residual block `block` (from 0) pools globally ([`NetSize::global_pooling`]).
    pub fn pools(&self, block: usize) -> bool {
        self.global_pooling && block % 2 == 1
    }

    /// Whether the network has a head beyond policy and value.
    pub fn has_auxiliary_heads(&self) -> bool {
        self.ownership || self.score
    }

    /// Default size for a game, by [`Game::NAME`], chosen to train and play at a useful speed on
    /// two CPU cores: what self-play's presets train (Go's for boards of 7x7 and up); unknown
    /// games get the connect-four size.
    pub fn default_for(game_name: &str) -> NetSize {
        match game_name {
            "tictactoe" => NetSize {
                value_hidden: 32,
                ..NetSize::new(2, 32)
            },
            "go" => NetSize::new(6, 48),
            _ => NetSize::new(4, 32),
        }
    }
}

/// The whole architecture: the chosen [`NetSize`] plus the input shape and action count that
/// come from the game. Stored in checkpoints and compared on load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NetConfig {
    /// Shape of one encoded position ([`Game::shape`]).
    pub input: Shape,
    /// Size of the action space ([`Game::num_actions`]).
    pub num_actions: usize,
    /// Tower and head sizes.
    pub size: NetSize,
}

impl NetConfig {
    /// The architecture of `size` for `game`'s encoding and action space.
    pub fn for_game<G: Game>(game: &G, size: NetSize) -> NetConfig {
        NetConfig {
            input: game.shape(),
            num_actions: game.num_actions(),
            size,
        }
    }

    /// The game's default architecture ([`NetSize::default_for`]).
    pub fn default_for<G: Game>(game: &G) -> NetConfig {
        NetConfig::for_game(game, NetSize::default_for(G::NAME))
    }

    /// Checks that every size is positive, so building the network cannot fail.
    pub fn validate(&self) -> Result<(), String> {
        let s = &self.size;
        let sizes = [
            ("input planes", self.input.planes),
            ("board height", self.input.height),
            ("board width", self.input.width),
            ("actions", self.num_actions),
            ("channels", s.channels),
            ("policy channels", s.policy_channels),
            ("value channels", s.value_channels),
            ("value hidden units", s.value_hidden),
        ];
        match sizes.iter().find(|(_, n)| *n == 0) {
            Some((name, _)) => Err(format!("network {name} must be positive")),
            None => Ok(()),
        }
    }

    /// Multiply-adds times two (FLOPs) of one position's forward pass as inference runs it,
    /// counting the convolutions and linear layers only (not the auxiliary heads, which
    /// inference skips).
    pub fn flops_per_position(&self) -> u64 {
        let cells = self.input.cells() as u64;
        let s = &self.size;
        let (c, p, v, h) = (
            s.channels as u64,
            s.policy_channels as u64,
            s.value_channels as u64,
            s.value_hidden as u64,
        );
        let conv3 = |cin: u64, cout: u64| 2 * cells * cin * cout * 9;
        let stem = conv3(self.input.planes as u64, c);
        let pooled = (0..s.blocks).filter(|&b| s.pools(b)).count() as u64;
        let tower = 2 * s.blocks as u64 * conv3(c, c) + pooled * 2 * (2 * c) * c;
        let policy = 2 * cells * c * p + 2 * cells * p * self.num_actions as u64;
        let value = 2 * cells * c * v + 2 * cells * v * h + 2 * h;
        stem + tower + policy + value
    }

    /// A one-line description for messages: `5 blocks x 64 channels`.
    pub fn describe_tower(&self) -> String {
        format!(
            "{} blocks x {} channels",
            self.size.blocks, self.size.channels
        )
    }
}
