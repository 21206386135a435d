//! Tromp-Taylor area scoring: a colour's stones plus the empty regions that touch only that
//! colour; the same with dead stones taken off first; each point's owner; seki.

use super::board::{BLACK, Board, EMPTY, WHITE};
use super::zobrist::MAX_CELLS;

/// (black area, white area) of the board as it stands; every stone counts as alive.
pub(crate) fn area(board: &Board) -> (u32, u32) {
    area_without(board, &[])
}

/// (black area, white area) with the stones on the padded points `dead` taken off first: their
/// points count as empty, for the colour whose live stones alone border their region.
pub(crate) fn area_without(board: &Board, dead: &[usize]) -> (u32, u32) {
    let mut open = [false; MAX_CELLS];
    dead.iter().for_each(|&p| open[p] = true);
    let mut area = [0u32; 2];
    let mut regions = Regions::new(board, open);
    for p in on_board(board) {
        if let Owner::Colour(c) = regions.owner_of(p) {
            area[c as usize - 1] += 1;
        }
    }
    (area[0], area[1])
}

/// Each point's owner at the end of a game, in action order: 1 Black, -1 White, 0 neither
/// (an empty region touching both colours, or none).
pub(crate) fn owners(board: &Board, out: &mut [i8]) {
    let mut regions = Regions::new(board, [false; MAX_CELLS]);
    for p in on_board(board) {
        out[board.action(p)] = match regions.owner_of(p) {
            Owner::Colour(BLACK) => 1,
            Owner::Colour(_) => -1,
            Owner::Neither => 0,
        };
    }
}

/// The stones of the live chains (not on the padded points `dead`) next to an empty region,
/// with the dead taken off, that touches both colours: seki at the end of a game, in action
/// order.
pub(crate) fn seki(board: &Board, dead: &[usize]) -> Vec<usize> {
    let mut open = [false; MAX_CELLS];
    dead.iter().for_each(|&p| open[p] = true);
    let mut regions = Regions::new(board, open);
    let mut chains = Vec::new();
    for p in on_board(board) {
        if regions.is_open(p) || chains.contains(&board.chain_of(p)) {
            continue;
        }
        let shared = board
            .neighbours(p)
            .into_iter()
            .any(|q| regions.is_open(q) && regions.owner_of(q) == Owner::Neither);
        if shared {
            chains.push(board.chain_of(p));
        }
    }
    on_board(board)
        .filter(|&p| !regions.is_open(p) && chains.contains(&board.chain_of(p)))
        .map(|p| board.action(p))
        .collect()
}

/// The on-board padded points.
fn on_board(board: &Board) -> impl Iterator<Item = usize> + '_ {
    let n = board.size();
    (0..n * n).map(|a| board.point(a))
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Owner {
    Colour(u8),
    Neither,
}

/// "Not flooded yet", in [`Regions::region`].
const UNSEEN: u16 = u16::MAX;

/// The board's open regions (empty points, and stones taken off) and whom each belongs to,
/// flooded as they are first asked about; no allocation, as rollouts end with a count.
struct Regions<'a> {
    board: &'a Board,
    /// Stones counted as empty.
    removed: [bool; MAX_CELLS],
    /// Each open point's region, once flooded.
    region: [u16; MAX_CELLS],
    /// Each region's owner.
    owners: [Owner; MAX_CELLS],
    regions: usize,
    stack: [u16; MAX_CELLS],
}

impl<'a> Regions<'a> {
    fn new(board: &'a Board, removed: [bool; MAX_CELLS]) -> Self {
        Regions {
            board,
            removed,
            region: [UNSEEN; MAX_CELLS],
            owners: [Owner::Neither; MAX_CELLS],
            regions: 0,
            stack: [0; MAX_CELLS],
        }
    }

    fn is_open(&self, p: usize) -> bool {
        self.board.colour(p) == EMPTY || self.removed[p]
    }

    /// Whom the point `p` counts for: a live stone's colour, or its open region's owner.
    fn owner_of(&mut self, p: usize) -> Owner {
        if !self.is_open(p) {
            return Owner::Colour(self.board.colour(p));
        }
        if self.region[p] == UNSEEN {
            self.flood(p);
        }
        self.owners[self.region[p] as usize]
    }

    /// Floods the open region holding `start`, numbering it, and records its owner.
    fn flood(&mut self, start: usize) {
        let id = self.regions as u16;
        self.regions += 1;
        let mut touches = 0u8;
        let mut top = 1;
        self.stack[0] = start as u16;
        self.region[start] = id;
        while top > 0 {
            top -= 1;
            let p = self.stack[top] as usize;
            for q in self.board.neighbours(p) {
                if self.is_open(q) {
                    if self.region[q] == UNSEEN {
                        self.region[q] = id;
                        self.stack[top] = q as u16;
                        top += 1;
                    }
                } else {
                    let colour = self.board.colour(q);
                    if colour == BLACK || colour == WHITE {
                        touches |= 1 << colour;
                    }
                }
            }
        }
        self.owners[id as usize] = match touches {
            t if t == 1 << BLACK => Owner::Colour(BLACK),
            t if t == 1 << WHITE => Owner::Colour(WHITE),
            _ => Owner::Neither,
        };
    }
}
