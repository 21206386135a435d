//! [`Game`] for [`Go`]: mostly delegation to the board, the notation and the encoder.

use rand::Rng;
use rzero_engine::{Action, Game, NotationError, Player, Shape, Status, Symmetry};

use super::zobrist::WHITE_TO_MOVE;
use super::{Go, GoConfig, GoInputs, encode, notation, score};

/// Rejection-sampling tries (with replacement) before `random_action` switches to sampling
/// without replacement, which always finishes but first copies the empty points.
const QUICK_TRIES: usize = 8;

impl Game for Go {
    type Config = GoConfig;
    const NAME: &'static str = "go";

    /// Panics on an invalid configuration; call [`GoConfig::validate`] or [`Go::try_new`] first.
    fn new(config: GoConfig) -> Self {
        Go::try_new(config).unwrap_or_else(|e| panic!("{e}"))
    }

    fn config(&self) -> &GoConfig {
        &self.config
    }

    fn num_actions(&self) -> usize {
        self.pass_action() + 1
    }

    fn shape(&self) -> Shape {
        Shape {
            planes: encode::planes(&self.config),
            height: self.size(),
            width: self.size(),
        }
    }

    fn to_move(&self) -> Player {
        self.to_move
    }

    fn ply(&self) -> usize {
        self.ply
    }

    fn status(&self) -> Status {
        self.outcome
    }

    fn legal_actions(&self, out: &mut Vec<Action>) {
        out.clear();
        if self.outcome.is_over() {
            return;
        }
        let n = self.size();
        for row in 0..n {
            for col in 0..n {
                if self.is_legal_point(self.board.point_at(row, col)) {
                    out.push(row * n + col);
                }
            }
        }
        out.push(self.pass_action());
    }

    fn is_legal(&self, action: Action) -> bool {
        let pass = self.pass_action();
        !self.outcome.is_over()
            && (action == pass || action < pass && self.is_legal_point(self.board.point(action)))
    }

    fn play(&mut self, action: Action) {
        debug_assert!(self.is_legal(action), "illegal Go action {action}");
        self.play_action(action);
    }

    /// Uniform over the legal actions: draws from the empty points plus pass (pass is always
    /// legal) and rejects illegal draws, first with replacement, then without.
    fn random_action<R: Rng + ?Sized>(&self, rng: &mut R, buf: &mut Vec<Action>) -> Option<Action> {
        if self.outcome.is_over() {
            return None;
        }
        let empties = self.board.empties();
        for _ in 0..QUICK_TRIES {
            let i = rng.random_range(0..=empties.len());
            let Some(&p) = empties.get(i) else {
                return Some(self.pass_action());
            };
            if self.is_legal_point(p as usize) {
                return Some(self.board.action(p as usize));
            }
        }
        buf.clear();
        buf.extend(empties.iter().map(|&p| p as usize));
        loop {
            let i = rng.random_range(0..=buf.len());
            let Some(&p) = buf.get(i) else {
                return Some(self.pass_action());
            };
            if self.is_legal_point(p) {
                return Some(self.board.action(p));
            }
            buf.swap_remove(i);
        }
    }

    fn encode(&self, out: &mut [f32]) {
        let mover = self.to_move.index();
        encode::encode(&self.board, &self.past, &self.config, mover, out);
    }

    /// Komi is left out when the network sees it, and the self-play spread always is.
    fn network_key(config: &GoConfig) -> GoConfig {
        let mut key = *config;
        key.inputs.komi_spread = 0.0;
        if key.inputs.komi {
            key.komi = 0.0;
        }
        key
    }

    /// Takes `trained`'s inputs (its spread left out); the history length cannot change, since
    /// the position keeps only as many earlier boards as its own.
    fn for_network(&self, trained: &GoConfig) -> Self {
        let mut seen = self.clone();
        if trained.history == self.config.history {
            seen.config.inputs = GoInputs {
                komi_spread: 0.0,
                ..trained.inputs
            };
        }
        seen
    }

    /// Area ownership of the board as it stands, every stone alive (Tromp-Taylor).
    fn final_ownership(&self) -> Option<Vec<i8>> {
        let mut owners = vec![0; self.pass_action()];
        score::owners(&self.board, &mut owners);
        Some(owners)
    }

    fn final_score(&self) -> Option<f32> {
        Some(self.score())
    }

    /// Komi drawn uniformly from `komi ± inputs.komi_spread` in steps of 0.5.
    fn selfplay_start<R: Rng + ?Sized>(&self, rng: &mut R) -> Self {
        let steps = (2.0 * self.config.inputs.komi_spread) as i32;
        let mut start = self.clone();
        if steps > 0 {
            start.config.komi += 0.5 * rng.random_range(-steps..=steps) as f32;
        }
        start
    }

    fn symmetries(&self) -> Vec<Symmetry> {
        Symmetry::dihedral(self.size(), self.num_actions())
    }

    fn action_name(&self, action: Action) -> String {
        notation::action_name(self.size(), action)
    }

    fn parse_action(&self, text: &str) -> Result<Action, NotationError> {
        notation::parse_action(self.size(), text)
    }

    fn hash(&self) -> u64 {
        match self.to_move {
            Player::First => self.board.hash(),
            Player::Second => self.board.hash() ^ WHITE_TO_MOVE,
        }
    }
}
