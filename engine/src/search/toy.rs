//! A toy game for the engine's unit tests: Nim with one pile, taking 1 to 3 stones, whoever
//! takes the last stone wins. A position is lost for the side to move exactly when the pile is a
//! multiple of 4, which gives the tests an exact truth to check against.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::evaluators::Evaluator;
use crate::game::{Action, Game, NotationError, Player, Shape, Status};
use crate::symmetry::Symmetry;

/// The starting pile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct NimConfig {
    pub pile: u32,
}

impl Default for NimConfig {
    fn default() -> Self {
        NimConfig { pile: 21 }
    }
}

/// A Nim position. Action `a` takes `a + 1` stones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Nim {
    config: NimConfig,
    pile: u32,
    ply: usize,
}

impl Nim {
    /// Stones left.
    pub fn pile(&self) -> u32 {
        self.pile
    }
}

impl fmt::Display for Nim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "pile {} ({:?} to move)", self.pile, self.to_move())
    }
}

impl Game for Nim {
    type Config = NimConfig;
    const NAME: &'static str = "nim";

    fn new(config: NimConfig) -> Self {
        Nim {
            config,
            pile: config.pile,
            ply: 0,
        }
    }

    fn config(&self) -> &NimConfig {
        &self.config
    }

    fn num_actions(&self) -> usize {
        3
    }

    fn shape(&self) -> Shape {
        Shape {
            planes: 1,
            height: 1,
            width: 1,
        }
    }

    fn to_move(&self) -> Player {
        if self.ply.is_multiple_of(2) {
            Player::First
        } else {
            Player::Second
        }
    }

    fn ply(&self) -> usize {
        self.ply
    }

    fn status(&self) -> Status {
        if self.pile == 0 {
            Status::Won(self.to_move().other())
        } else {
            Status::Ongoing
        }
    }

    fn legal_actions(&self, out: &mut Vec<Action>) {
        out.clear();
        out.extend(0..(self.pile.min(3) as usize));
    }

    fn is_legal(&self, action: Action) -> bool {
        action < 3 && (action as u32) < self.pile
    }

    fn play(&mut self, action: Action) {
        self.pile -= action as u32 + 1;
        self.ply += 1;
    }

    fn encode(&self, out: &mut [f32]) {
        out[0] = self.pile as f32;
    }

    fn symmetries(&self) -> Vec<Symmetry> {
        vec![Symmetry::identity(1, 3)]
    }

    fn action_name(&self, action: Action) -> String {
        (action + 1).to_string()
    }

    fn parse_action(&self, text: &str) -> Result<Action, NotationError> {
        match text.trim().parse::<usize>() {
            Ok(n @ 1..=3) => Ok(n - 1),
            _ => Err(NotationError(format!(
                "bad Nim move '{text}': take 1, 2 or 3"
            ))),
        }
    }

    fn hash(&self) -> u64 {
        (u64::from(self.pile) << 1 | (self.ply % 2) as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)
    }
}

/// A deterministic evaluator whose answers depend only on the position (and differ between
/// positions), for tests that compare ways of driving a search.
#[derive(Clone, Debug, Default)]
pub struct HashEvaluator {
    pub calls: usize,
    pub positions: usize,
}

impl Evaluator<Nim> for HashEvaluator {
    fn evaluate(&mut self, positions: &[Nim], priors: &mut [f32], values: &mut [f32]) {
        self.calls += 1;
        self.positions += positions.len();
        for (i, g) in positions.iter().enumerate() {
            let h = g.hash() ^ g.ply() as u64;
            let p = &mut priors[i * 3..i * 3 + 3];
            let mut sum = 0.0;
            for (a, x) in p.iter_mut().enumerate() {
                *x = if g.is_legal(a) {
                    1.0 + ((h >> (8 * a)) & 0xff) as f32 / 64.0
                } else {
                    0.0
                };
                sum += *x;
            }
            p.iter_mut().for_each(|x| *x /= sum);
            values[i] = ((h >> 40) & 0xff) as f32 / 127.5 - 1.0;
        }
    }
}
