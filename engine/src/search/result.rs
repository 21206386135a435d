//! What a search reports, and the choice of the move to play.

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::game::{Action, Game};

use super::gumbel::{self, Sigma};
use super::tree::{Node, Proof, ROOT};
use super::{Algorithm, Search, SearchError};

/// The statistics of the root after a search. Vectors run over the whole action space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchResult {
    /// The move the search plays.
    pub action: Action,
    /// Visits of each action (those of a reused tree included).
    pub visits: Vec<u32>,
    /// Mean value of each action for the player to move; 0 where unvisited or illegal.
    pub q: Vec<f32>,
    /// The policy training target: the visit distribution for UCT and PUCT, the improved
    /// policy for Gumbel.
    pub policy: Vec<f32>,
    /// Gumbel's `softmax(logits + sigma(completed Q))`; `None` for UCT and PUCT.
    pub improved_policy: Option<Vec<f32>>,
    /// Value of the root for the player to move (exact when proven).
    pub value: f32,
    /// The root's proven outcome for the player to move, when the solver found one.
    pub proven: Option<Proof>,
    /// The principal variation: `action`, then the most visited reply at each step.
    pub pv: Vec<Action>,
    /// Simulations of this search (not counting a reused tree's).
    pub simulations: u32,
}

impl SearchResult {
    /// The visited actions with their share of the visits, most visited first.
    pub fn top(&self) -> Vec<(Action, f32)> {
        let total: u32 = self.visits.iter().sum();
        let mut top: Vec<(Action, f32)> = (0..self.visits.len())
            .filter(|&a| self.visits[a] > 0)
            .map(|a| (a, self.visits[a] as f32 / total as f32))
            .collect();
        top.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0.cmp(&y.0)));
        top
    }
}

/// Orders children by visits, then by Q: the better one is greater.
fn more_visited(a: &Node, b: &Node) -> bool {
    (a.visits, a.q()) > (b.visits, b.q())
}

impl<G: Game> Search<G> {
    /// The root's statistics and the move to play. With temperature > 0 the move is sampled
    /// (from the search's seeded random numbers), so two calls may differ.
    pub fn result(&mut self) -> Result<SearchResult, SearchError> {
        let root = *self.tree.root();
        if !root.is_expanded() {
            return Err(SearchError::NotSearched);
        }
        let chosen = self.choose_child();
        let mut visits = vec![0; self.num_actions];
        let mut q = vec![0.0; self.num_actions];
        for c in self.tree.children(ROOT as usize) {
            visits[c.action()] = c.visits;
            q[c.action()] = if c.visits > 0 { c.q() } else { 0.0 };
        }
        let improved = self.sigma().map(|sigma| {
            gumbel::improved_policy(&self.tree, ROOT as usize, sigma, &mut self.floats);
            self.spread(&self.floats)
        });
        let policy = improved.clone().unwrap_or_else(|| self.visit_policy());
        Ok(SearchResult {
            action: self.tree.node(chosen).action(),
            visits,
            q,
            policy,
            improved_policy: improved,
            value: root.flip_view(root.q()),
            proven: root
                .proof
                .map(|p| Proof::from_value(root.flip_view(p.value()))),
            pv: self.principal_variation(chosen),
            simulations: self.episode.simulations,
        })
    }

    fn sigma(&self) -> Option<Sigma> {
        match self.config.algorithm {
            Algorithm::Gumbel {
                c_visit, c_scale, ..
            } => Some(Sigma { c_visit, c_scale }),
            _ => None,
        }
    }

    /// A per-child vector of the root spread over the action space.
    fn spread(&self, per_child: &[f32]) -> Vec<f32> {
        let mut out = vec![0.0; self.num_actions];
        for (c, &x) in self.tree.children(ROOT as usize).iter().zip(per_child) {
            out[c.action()] = x;
        }
        out
    }

    /// Visit shares of the root's children (the priors before any visit).
    fn visit_policy(&self) -> Vec<f32> {
        let children = self.tree.children(ROOT as usize);
        let total: u32 = children.iter().map(|c| c.visits).sum();
        let shares: Vec<f32> = children
            .iter()
            .map(|c| match total {
                0 => c.prior,
                _ => c.visits as f32 / total as f32,
            })
            .collect();
        self.spread(&shares)
    }

    /// The root child to play (arena index). With the solver, a proven win is always played,
    /// proven losses are avoided while anything else remains, and a proven draw is preferred to
    /// unproven moves that look losing (Q < 0).
    fn choose_child(&mut self) -> usize {
        let children = self.tree.children(ROOT as usize);
        let has = |p: Proof| children.iter().any(|c| c.proof == Some(p));
        let solver = self.config.solver;
        let win = solver && has(Proof::Win);
        let draw = solver && has(Proof::Draw);
        let avoid_loss = solver && children.iter().any(|c| c.proof != Some(Proof::Loss));
        let allowed = |c: &Node| match c.proof {
            _ if win => c.proof == Some(Proof::Win),
            Some(Proof::Loss) => !avoid_loss,
            None => !(draw && c.q() < 0.0),
            _ => true,
        };
        let first = self.tree.root().children().start;
        if let Some(sigma) = self.sigma() {
            let tree = &self.tree;
            let ok = |i: usize| allowed(&tree.children(ROOT as usize)[i]);
            if let Some(best) = self.gumbel.choose(tree, sigma, &mut self.floats, ok) {
                return best;
            }
        }
        let temperature = self.config.temperature;
        let children = self.tree.children(ROOT as usize);
        first + by_visits(children, temperature, &mut self.rng, allowed)
    }

    /// The chosen move, then the most visited child at each step down.
    pub(super) fn principal_variation(&self, chosen: usize) -> Vec<Action> {
        let mut pv = vec![self.tree.node(chosen).action()];
        let mut node = chosen;
        loop {
            let range = self.tree.node(node).children();
            let best = range
                .clone()
                .fold(None, |best: Option<usize>, i| match best {
                    Some(b) if !more_visited(self.tree.node(i), self.tree.node(b)) => best,
                    _ => Some(i),
                });
            match best {
                Some(b) if self.tree.node(b).visits > 0 => {
                    pv.push(self.tree.node(b).action());
                    node = b;
                }
                _ => return pv,
            }
        }
    }
}

/// Position of the child to play among `children`: the most visited (ties by Q, then the first)
/// at temperature 0, else sampled in proportion to `visits^(1 / temperature)`. Only children
/// passing `allowed` are considered when any does. Before any visit, the highest prior.
fn by_visits<R: Rng>(
    children: &[Node],
    temperature: f32,
    rng: &mut R,
    allowed: impl Fn(&Node) -> bool,
) -> usize {
    let pool: Vec<usize> = match (0..children.len())
        .filter(|&i| allowed(&children[i]))
        .collect()
    {
        v if Vec::is_empty(&v) => (0..children.len()).collect(),
        v => v,
    };
    let most = pool.iter().map(|&i| children[i].visits).max().unwrap_or(0);
    if most == 0 {
        let by_prior = |&i: &usize| children[i].prior;
        return pool
            .iter()
            .copied()
            .reduce(|b, i| if by_prior(&i) > by_prior(&b) { i } else { b })
            .unwrap_or(0);
    }
    if temperature > 0.0 {
        let weight = |i: usize| {
            (f64::from(children[i].visits) / f64::from(most)).powf(1.0 / f64::from(temperature))
        };
        let total: f64 = pool.iter().map(|&i| weight(i)).sum();
        let mut x = rng.random::<f64>() * total;
        for &i in &pool {
            x -= weight(i);
            if x < 0.0 {
                return i;
            }
        }
    }
    pool.iter()
        .copied()
        .reduce(|b, i| {
            if more_visited(&children[i], &children[b]) {
                i
            } else {
                b
            }
        })
        .unwrap_or(0)
}
