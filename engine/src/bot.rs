//! Bots: one interface for everything that picks moves (random play, tree search with any
//! evaluator, the exact solver), so matches, tests and the command line treat them alike.

use rand::SeedableRng;
use rand::rngs::SmallRng;

use crate::evaluators::{AuxiliaryHeads, Evaluator, RolloutEvaluator};
use crate::game::{Action, Game};
use crate::minimax::{Minimax, MinimaxError};
use crate::search::{Search, SearchConfig, SearchError, SearchResult};

/// A move and what the bot thinks of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// The move.
    pub action: Action,
    /// The bot's value of the position for the side to move, in [-1, 1], if it has one.
    pub value: Option<f32>,
    /// Candidate moves with their share (of visits, or of the optimal moves), best first.
    pub top: Vec<(Action, f32)>,
    /// The expected line, starting with `action`.
    pub pv: Vec<Action>,
}

impl Decision {
    /// A bare decision: the move and nothing else.
    pub fn just(action: Action) -> Decision {
        Decision {
            action,
            value: None,
            top: vec![(action, 1.0)],
            pv: vec![action],
        }
    }
}

/// Why a bot could not move.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BotError {
    /// The game is finished.
    #[error("the game is over: there is no move to choose")]
    GameOver,
    /// The search refused.
    #[error(transparent)]
    Search(#[from] SearchError),
    /// The exact solver refused.
    #[error(transparent)]
    Minimax(#[from] MinimaxError),
    /// Anything else (a bot wrapping an external engine, a network...).
    #[error("{0}")]
    Other(String),
}

/// Something that picks moves.
pub trait Bot<G: Game>: Send {
    /// A short name for tables and logs.
    fn name(&self) -> String;

    /// The move to play in `game`.
    fn choose(&mut self, game: &G) -> Result<Decision, BotError>;

    /// `action` was just played, by either side, in `game` (the position before it): a bot
    /// may keep what it learned below that move.
    fn observe(&mut self, _game: &G, _action: Action) {}

    /// A new game begins: forget the old one.
    fn reset(&mut self) {}

    /// [`Bot::choose`] with its search in view: `go_on` sees the tree after each batch of leaves
    /// and returns `false` to end the search early (the move is then chosen from what it found;
    /// the next search spends a whole budget). `None` for a bot without a search tree.
    fn choose_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Decision, BotError>> {
        let _ = (game, go_on);
        None
    }

    /// Its network's auxiliary heads on each of `positions` (see [`Evaluator::heads`]); `None`
    /// for a bot without them.
    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        let _ = positions;
        None
    }
}

/// Uniformly random legal moves, seeded.
#[derive(Clone, Debug)]
pub struct RandomBot {
    rng: SmallRng,
    buf: Vec<Action>,
}

impl RandomBot {
    /// A random player whose choices follow from `seed`.
    pub fn new(seed: u64) -> RandomBot {
        RandomBot {
            rng: SmallRng::seed_from_u64(seed),
            buf: Vec::new(),
        }
    }
}

impl<G: Game> Bot<G> for RandomBot {
    fn name(&self) -> String {
        "random".into()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        let action = game
            .random_action(&mut self.rng, &mut self.buf)
            .ok_or(BotError::GameOver)?;
        Ok(Decision::just(action))
    }
}

/// Moves a player makes only when every other loses (Go: filling its own true eye), for the
/// side to move in the position given.
pub type Avoid<G> = fn(&G, Action) -> bool;

/// The search value (Q) at or below which a move counts as lost: a 5% win rate.
pub const LOST_Q: f32 = -0.9;

/// Tree search with any evaluator, reusing its tree across moves it is told about.
#[derive(Debug)]
pub struct MctsBot<G: Game, E> {
    name: String,
    config: SearchConfig,
    evaluator: E,
    search: Option<Search<G>>,
    last: Option<SearchResult>,
    avoid: Option<Avoid<G>>,
}

impl<G: Game, E: Evaluator<G>> MctsBot<G, E> {
    /// A bot called `name` searching with `config` and `evaluator`.
    pub fn new(
        name: impl Into<String>,
        config: SearchConfig,
        evaluator: E,
    ) -> Result<Self, SearchError> {
        config.validate()?;
        Ok(MctsBot {
            name: name.into(),
            config,
            evaluator,
            search: None,
            last: None,
            avoid: None,
        })
    }

    /// The bot, playing a move `avoid` names only when the search finds every other visited
    /// move lost (Q at most [`LOST_Q`]) and that one not.
    pub fn avoiding(mut self, avoid: Avoid<G>) -> Self {
        self.avoid = Some(avoid);
        self
    }

    /// The search configuration.
    pub fn config(&self) -> &SearchConfig {
        &self.config
    }

    /// The evaluator.
    pub fn evaluator_mut(&mut self) -> &mut E {
        &mut self.evaluator
    }

    /// The full result of the last search, for inspection.
    pub fn last_result(&self) -> Option<&SearchResult> {
        self.last.as_ref()
    }
}

impl<G: Game> MctsBot<G, RolloutEvaluator<G>> {
    /// `mcts`: rollout UCT (c = 2, one random rollout per leaf) with the MCTS-solver on.
    pub fn uct(simulations: u32, seed: u64) -> Result<Self, SearchError> {
        let config = SearchConfig {
            solver: true,
            seed,
            ..SearchConfig::uct(simulations)
        };
        MctsBot::new("mcts", config, RolloutEvaluator::new(1, seed ^ 0x5eed))
    }
}

/// Whether the search root is `game` (same stones, side to move and move number).
fn same_position<G: Game>(a: &G, b: &G) -> bool {
    a.hash() == b.hash() && a.ply() == b.ply() && a.to_move() == b.to_move()
}

impl<G: Game, E: Evaluator<G> + Send> Bot<G> for MctsBot<G, E> {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        self.search_and_choose(game, &mut |_| true)
    }

    fn observe(&mut self, game: &G, action: Action) {
        if let Some(s) = &mut self.search
            && same_position(s.root(), game)
            && s.advance(action).is_err()
        {
            self.search = None;
        }
    }

    fn reset(&mut self) {
        self.search = None;
        self.last = None;
    }

    fn choose_watched(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Option<Result<Decision, BotError>> {
        Some(self.search_and_choose(game, go_on))
    }

    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        self.evaluator.auxiliary_heads(positions)
    }
}

impl<G: Game, E: Evaluator<G> + Send> MctsBot<G, E> {
    /// Searches `game` (reusing the tree where it is the root) while `go_on` agrees.
    fn search_and_choose(
        &mut self,
        game: &G,
        go_on: &mut dyn FnMut(&Search<G>) -> bool,
    ) -> Result<Decision, BotError> {
        if game.status().is_over() {
            return Err(BotError::GameOver);
        }
        let search = match &mut self.search {
            Some(s) if same_position(s.root(), game) => s,
            Some(s) => {
                s.set_root(game.clone())?;
                s
            }
            none => none.insert(Search::new(game.clone(), self.config)?),
        };
        let result = search.run_until(&mut self.evaluator, go_on);
        // A search ended early would otherwise be resumed, not begun, by the next one.
        search.restart();
        let result = result?;
        let mut decision = Decision {
            action: result.action,
            value: Some(result.value),
            top: result.top(),
            pv: result.pv.clone(),
        };
        if let Some(action) = self.avoid.and_then(|avoid| instead(game, &result, avoid)) {
            decision.action = action;
            decision.pv = vec![action];
        }
        self.last = Some(result);
        Ok(decision)
    }
}

/// The move to play instead of the search's choice when `avoid` names that: the most visited
/// move it does not name (ties by Q), unless that one is lost and the choice is not. `None` to
/// keep the choice.
fn instead<G: Game>(game: &G, result: &SearchResult, avoid: Avoid<G>) -> Option<Action> {
    let chosen = result.action;
    if !avoid(game, chosen) {
        return None;
    }
    let best = (0..result.visits.len())
        .filter(|&a| result.visits[a] > 0 && a != chosen && !avoid(game, a))
        .max_by(|&a, &b| {
            (result.visits[a].cmp(&result.visits[b])).then(result.q[a].total_cmp(&result.q[b]))
        })?;
    let lost = |a: Action| result.q[a] <= LOST_Q;
    (!lost(best) || lost(chosen)).then_some(best)
}

/// The perfect player of a small game: plays an optimal move, uniformly at random among them
/// with a seed, or the first one without.
#[derive(Clone, Debug)]
pub struct MinimaxBot<G> {
    solver: Minimax<G>,
    rng: Option<SmallRng>,
}

impl<G: Game> MinimaxBot<G> {
    /// A perfect player; `seed` makes it choose randomly among the optimal moves.
    pub fn new(seed: Option<u64>) -> Self {
        MinimaxBot {
            solver: Minimax::new(),
            rng: seed.map(SmallRng::seed_from_u64),
        }
    }

    /// The solver (to ask for values directly).
    pub fn solver(&mut self) -> &mut Minimax<G> {
        &mut self.solver
    }
}

impl<G: Game> Bot<G> for MinimaxBot<G> {
    fn name(&self) -> String {
        "minimax".into()
    }

    fn choose(&mut self, game: &G) -> Result<Decision, BotError> {
        if game.status().is_over() {
            return Err(BotError::GameOver);
        }
        let best = self.solver.best_actions(game)?;
        let action = match &mut self.rng {
            Some(rng) => best[rand::Rng::random_range(rng, 0..best.len())],
            None => best[0],
        };
        let mut after = game.clone();
        after.play(action);
        let mut pv = vec![action];
        pv.extend(self.solver.principal_variation(&after)?);
        let share = 1.0 / best.len() as f32;
        Ok(Decision {
            action,
            value: Some(self.solver.value(game)?),
            top: best.iter().map(|&a| (a, share)).collect(),
            pv,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::toy::{Nim, NimConfig};

    fn play(a: &mut dyn Bot<Nim>, b: &mut dyn Bot<Nim>, pile: u32) -> bool {
        let mut game = Nim::new(NimConfig { pile });
        let mut first_to_move = true;
        while !game.status().is_over() {
            let bot: &mut dyn Bot<Nim> = if first_to_move { &mut *a } else { &mut *b };
            let action = bot.choose(&game).unwrap().action;
            a.observe(&game, action);
            b.observe(&game, action);
            game.play(action);
            first_to_move = !first_to_move;
        }
        !first_to_move
    }

    #[test]
    fn bots_play_nim_as_theory_says() {
        let mut perfect = MinimaxBot::new(Some(1));
        let mut mcts = MctsBot::uct(2_000, 2).unwrap();
        let mut random = RandomBot::new(3);
        for pile in [9, 10, 13, 14, 15] {
            assert!(
                play(&mut perfect, &mut random, pile),
                "perfect wins from {pile}"
            );
            assert!(play(&mut mcts, &mut perfect, pile), "mcts wins from {pile}");
        }
        assert!(
            !play(&mut mcts, &mut perfect, 12),
            "12 is lost for the first player"
        );
        let over = Nim::new(NimConfig { pile: 0 });
        assert_eq!(Bot::choose(&mut mcts, &over), Err(BotError::GameOver));
        assert_eq!(Bot::choose(&mut random, &over), Err(BotError::GameOver));
    }

    /// Nim's "take one stone", as a move to avoid.
    fn take_one(_: &Nim, action: Action) -> bool {
        action == 0
    }

    #[test]
    fn an_avoided_move_is_played_only_when_every_other_loses() {
        // From 5 only taking one wins (4 left): played although avoided.
        let five = Nim::new(NimConfig { pile: 5 });
        for seed in 0..5 {
            let mut bot = MctsBot::uct(2_000, seed).unwrap().avoiding(take_one);
            assert_eq!(
                Bot::choose(&mut bot, &five).unwrap().action,
                0,
                "seed {seed}"
            );
        }
        // From 8 every move loses: then never the avoided one, where the plain search picks it.
        let eight = Nim::new(NimConfig { pile: 8 });
        let mut plain_picks_it = false;
        for seed in 0..20 {
            let mut bot = MctsBot::uct(2_000, seed).unwrap().avoiding(take_one);
            let decision = Bot::choose(&mut bot, &eight).unwrap();
            assert_ne!(decision.action, 0, "seed {seed}");
            assert_eq!(decision.pv[0], decision.action);
            let mut plain = MctsBot::uct(2_000, seed).unwrap();
            plain_picks_it |= Bot::choose(&mut plain, &eight).unwrap().action == 0;
        }
        assert!(plain_picks_it, "some seed's plain search takes one from 8");
    }
}
