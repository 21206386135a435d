//! The root's moves as analysis tools show them (GTP's `lz-analyze`, `kata-analyze`): every
//! child with its visits, value, prior and principal variation, readable during a search.

use crate::game::{Action, Game};

use super::Search;
use super::tree::ROOT;

/// One move of the root as the search sees it now.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveStats {
    /// The move.
    pub action: Action,
    /// Completed visits below it.
    pub visits: u32,
    /// Its mean value for the player to move at the root, in [-1, 1]: 0 before any visit, exact when proven.
    pub q: f32,
    /// Its prior probability.
    pub prior: f32,
    /// The expected line: the move, then the most visited reply at each step.
    pub pv: Vec<Action>,
}

impl<G: Game> Search<G> {
    /// The root's moves, most visited first (ties by value), unvisited ones after by prior;
    /// empty before the root has been evaluated.
    pub fn analysis(&self) -> Vec<MoveStats> {
        if !self.tree.root().is_expanded() {
            return Vec::new();
        }
        let mut order: Vec<usize> = self.tree.root().children().collect();
        order.sort_by(|&a, &b| {
            let (a, b) = (self.tree.node(a), self.tree.node(b));
            (b.visits.cmp(&a.visits))
                .then(b.q().total_cmp(&a.q()))
                .then(b.prior.total_cmp(&a.prior))
        });
        order
            .into_iter()
            .map(|i| {
                let node = self.tree.node(i);
                MoveStats {
                    action: node.action(),
                    visits: node.visits,
                    q: node.q(),
                    prior: node.prior,
                    pv: self.principal_variation(i),
                }
            })
            .collect()
    }

    /// Completed visits of the root's children (those of a reused tree included).
    pub fn root_visits(&self) -> u32 {
        self.tree
            .children(ROOT as usize)
            .iter()
            .map(|c| c.visits)
            .sum()
    }
}
