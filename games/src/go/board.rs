//! The board: stones, chains with pseudo-liberty counts, captures and the Zobrist hash of the stones.
//!
//! Points live on a padded grid of width `w = n + 1`: the cell at row `r`, column `c` is
//! `(r + 1) * w + c`, so the four neighbours of any interior point are `p ± 1` and `p ± w`, and the
//! extra column plus the rows below and above are border. Point 0 is border, so it doubles as "no
//! chain" and "no ko point".
//!
//! A chain's pseudo-liberty count is the number of (stone, empty neighbour) pairs; an empty point
//! next to the chain `k` times contributes `k`. That is exact enough for Go: a chain has a liberty
//! other than `p` iff its count exceeds its adjacencies to `p`, and is captured by a stone at `p`
//! iff the two are equal. Stones of a chain form a circular list through `next`.

use super::geometry::{ACTIONS, POINTS, padded};
use super::zobrist::STONE_KEYS;

/// An empty point.
pub(crate) const EMPTY: u8 = 0;
/// A black stone.
pub(crate) const BLACK: u8 = 1;
/// A white stone.
pub(crate) const WHITE: u8 = 2;
/// Off the board.
pub(crate) const BORDER: u8 = 3;
/// "No point": the chain id of non-stones and the absent ko point.
pub(crate) const NONE: u16 = 0;

/// The per-chain counters, stored at the chain's root point.
#[derive(Clone, Copy, Default, Debug)]
struct ChainInfo {
    libs: u16,
    size: u16,
}

/// What a move at an empty point would do, worked out without playing it.
#[derive(Default)]
pub(crate) struct Probe {
    /// The move leaves its chain a liberty (possibly one it captures): it is not suicide.
    pub(crate) legal: bool,
    /// Roots of the distinct opponent chains it captures.
    captured: [u16; 4],
    count: usize,
}

/// Stones and chains on an `n` x `n` board.
pub(crate) struct Board {
    n: usize,
    w: usize,
    colour: Vec<u8>,
    /// Root of each stone's chain; `NONE` elsewhere.
    chain: Vec<u16>,
    /// Next stone in the same chain (circular).
    next: Vec<u16>,
    /// Chain counters, indexed by root.
    info: Vec<ChainInfo>,
    /// The empty points, in no particular order, and each one's index in that list.
    empties: Vec<u16>,
    empty_pos: Vec<u16>,
    /// Stone bitboards over padded points: `words` words for Black, then `words` for White.
    bits: Vec<u64>,
    words: usize,
    hash: u64,
    captures: [u32; 2],
}

impl Board {
    /// The empty `n` x `n` board.
    pub(crate) fn new(n: usize) -> Board {
        let w = n + 1;
        let cells = (n + 2) * w;
        let words = cells.div_ceil(64);
        let mut board = Board {
            n,
            w,
            colour: vec![BORDER; cells],
            chain: vec![NONE; cells],
            next: vec![NONE; cells],
            info: vec![ChainInfo::default(); cells],
            empties: Vec::with_capacity(n * n),
            empty_pos: vec![0; cells],
            bits: vec![0; 2 * words],
            words,
            hash: 0,
            captures: [0; 2],
        };
        for a in 0..n * n {
            let p = board.point(a);
            board.colour[p] = EMPTY;
            board.push_empty(p);
        }
        board
    }

    /// The board side.
    pub(crate) fn size(&self) -> usize {
        self.n
    }

    /// The padded point of action `a < n * n`.
    #[inline]
    pub(crate) fn point(&self, a: usize) -> usize {
        POINTS[self.n][a] as usize
    }

    /// The action of an on-board padded point.
    #[inline]
    pub(crate) fn action(&self, p: usize) -> usize {
        ACTIONS[self.n][p] as usize
    }

    /// The padded point at `row`, `col`.
    #[inline]
    pub(crate) fn point_at(&self, row: usize, col: usize) -> usize {
        padded(self.n, row, col)
    }

    /// `EMPTY`, `BLACK` or `WHITE` at an on-board point.
    #[inline]
    pub(crate) fn colour(&self, p: usize) -> u8 {
        self.colour[p]
    }

    /// The Zobrist hash of the stones.
    pub(crate) fn hash(&self) -> u64 {
        self.hash
    }

    /// Stones captured so far by Black and by White.
    pub(crate) fn captures(&self) -> [u32; 2] {
        self.captures
    }

    /// The empty points (padded), in no particular order.
    #[inline]
    pub(crate) fn empties(&self) -> &[u16] {
        &self.empties
    }

    /// Both stone bitboards, Black's words then White's.
    pub(crate) fn bits(&self) -> &[u64] {
        &self.bits
    }

    /// Words per colour in [`Board::bits`].
    pub(crate) fn words(&self) -> usize {
        self.words
    }

    /// The four neighbours of an on-board point (some may be border).
    #[inline]
    pub(crate) fn neighbours(&self, p: usize) -> [usize; 4] {
        [p - self.w, p - 1, p + 1, p + self.w]
    }

    /// The distinct liberties of the chain through the stone at `p`, counted up to `cap <= 4`.
    pub(crate) fn liberties(&self, p: usize, cap: usize) -> usize {
        let mut found = [0; 4];
        let mut count = 0;
        let mut s = p;
        loop {
            for q in self.neighbours(s) {
                if self.colour[q] == EMPTY && !found[..count].contains(&q) {
                    found[count] = q;
                    count += 1;
                    if count == cap {
                        return cap;
                    }
                }
            }
            s = self.next[s] as usize;
            if s == p {
                return count;
            }
        }
    }

    /// The number of padded points: one more than the largest point.
    pub(crate) fn padded_len(&self) -> usize {
        self.colour.len()
    }

    /// The four diagonal neighbours of an on-board point (some may be border: below the
    /// bottom-left point the grid has no cell, so point 0, border, stands for it).
    #[inline]
    pub(crate) fn diagonals(&self, p: usize) -> [usize; 4] {
        let w = self.w;
        [p.saturating_sub(w + 1), p - w + 1, p + w - 1, p + w + 1]
    }

    /// The chain of the stone at `p` (its root point); `NONE` for an empty point.
    #[inline]
    pub(crate) fn chain_of(&self, p: usize) -> u16 {
        self.chain[p]
    }

    /// Whether `colour` may play at the empty point `p` without suicide, and what it captures.
    #[inline]
    pub(crate) fn probe(&self, p: usize, colour: u8) -> Probe {
        let nb = self.neighbours(p);
        let roots = nb.map(|q| self.chain[q]);
        let mut probe = Probe::default();
        for (&q, &root) in nb.iter().zip(&roots) {
            match self.colour[q] {
                EMPTY => probe.legal = true,
                BORDER => {}
                c => {
                    let libs = self.info[root as usize].libs;
                    // A chain touches `p` at most 4 times, so more pseudo-liberties mean it
                    // keeps a liberty: own chains make the move legal, others are not captured.
                    if libs > 4 {
                        probe.legal |= c == colour;
                        continue;
                    }
                    let adjacent = roots.iter().filter(|&&r| r == root).count() as u16;
                    if c == colour {
                        probe.legal |= libs > adjacent;
                    } else if libs == adjacent && !probe.captured[..probe.count].contains(&root) {
                        probe.captured[probe.count] = root;
                        probe.count += 1;
                        probe.legal = true;
                    }
                }
            }
        }
        probe
    }

    /// Whether `colour` playing at the empty point `p` would leave a chain of more than one
    /// stone with a single liberty and capture nothing: a self-atari, which random playouts
    /// avoid so that seki survives them.
    pub(crate) fn is_self_atari(&self, p: usize, colour: u8, probe: &Probe) -> bool {
        if probe.count > 0 {
            return false;
        }
        let mut liberties = [NONE as usize; 2];
        let mut found = 0;
        let mut stones = 1;
        let mut note = |q: usize, found: &mut usize| {
            if self.colour[q] == EMPTY && q != p && !liberties[..(*found).min(2)].contains(&q) {
                if *found < 2 {
                    liberties[*found] = q;
                }
                *found += 1;
            }
        };
        let nb = self.neighbours(p);
        for q in nb {
            note(q, &mut found);
        }
        let roots = nb.map(|q| (self.colour[q] == colour).then_some(self.chain[q]));
        for (i, root) in roots.iter().enumerate() {
            let Some(root) = *root else { continue };
            if roots[..i].contains(&Some(root)) {
                continue;
            }
            let mut s = root as usize;
            loop {
                stones += 1;
                for t in self.neighbours(s) {
                    note(t, &mut found);
                }
                if found >= 2 {
                    return false;
                }
                s = self.next[s] as usize;
                if s == root as usize {
                    break;
                }
            }
        }
        stones > 1 && found < 2
    }

    /// The stone hash after `colour` plays at `p`, given `probe` for that move.
    #[inline]
    pub(crate) fn hash_after(&self, p: usize, colour: u8, probe: &Probe) -> u64 {
        let keys = &STONE_KEYS[colour as usize - 1];
        let their_keys = &STONE_KEYS[2 - colour as usize];
        let mut hash = self.hash ^ keys[p];
        for &root in &probe.captured[..probe.count] {
            let mut s = root as usize;
            loop {
                hash ^= their_keys[s];
                s = self.next[s] as usize;
                if s == root as usize {
                    break;
                }
            }
        }
        hash
    }

    /// Plays a legal (non-suicide) stone of `colour` at the empty point `p`, captures, and returns
    /// the new simple-ko point (`NONE` unless exactly one stone was taken by a lone stone left in
    /// atari).
    pub(crate) fn play(&mut self, p: usize, colour: u8) -> u16 {
        self.place(p, colour);
        let nb = self.neighbours(p);
        for q in nb {
            if self.colour[q] == colour && self.chain[q] != self.chain[p] {
                self.merge(self.chain[p] as usize, self.chain[q] as usize);
            }
        }
        let mut taken = 0;
        let mut last = NONE;
        for q in nb {
            if self.colour[q] == 3 - colour && self.info[self.chain[q] as usize].libs == 0 {
                taken += self.remove_chain(self.chain[q] as usize, colour);
                last = q as u16;
            }
        }
        self.captures[colour as usize - 1] += taken;
        let own = self.info[self.chain[p] as usize];
        if taken == 1 && own.size == 1 && own.libs == 1 {
            last
        } else {
            NONE
        }
    }

    /// Puts a lone stone on `p` and takes `p` from its neighbours' liberties.
    fn place(&mut self, p: usize, colour: u8) {
        self.colour[p] = colour;
        self.chain[p] = p as u16;
        self.next[p] = p as u16;
        self.remove_empty(p);
        self.toggle_stone(p, colour);
        let mut libs = 0;
        for q in self.neighbours(p) {
            match self.colour[q] {
                EMPTY => libs += 1,
                BLACK | WHITE => self.info[self.chain[q] as usize].libs -= 1,
                _ => {}
            }
        }
        self.info[p] = ChainInfo { libs, size: 1 };
    }

    /// Joins the chains rooted at `a` and `b`, relabelling the smaller one.
    fn merge(&mut self, a: usize, b: usize) {
        let (big, small) = if self.info[a].size >= self.info[b].size {
            (a, b)
        } else {
            (b, a)
        };
        let mut s = small;
        loop {
            self.chain[s] = big as u16;
            s = self.next[s] as usize;
            if s == small {
                break;
            }
        }
        self.next.swap(big, small);
        self.info[big].libs += self.info[small].libs;
        self.info[big].size += self.info[small].size;
    }

    /// Removes the chain rooted at `root`, giving liberties back to the `capturer`'s chains next to
    /// it. Returns the number of stones removed.
    fn remove_chain(&mut self, root: usize, capturer: u8) -> u32 {
        let mut s = root;
        let mut count = 0;
        loop {
            self.colour[s] = EMPTY;
            self.chain[s] = NONE;
            self.push_empty(s);
            self.toggle_stone(s, 3 - capturer);
            for t in self.neighbours(s) {
                if self.colour[t] == capturer {
                    self.info[self.chain[t] as usize].libs += 1;
                }
            }
            count += 1;
            s = self.next[s] as usize;
            if s == root {
                break;
            }
        }
        count
    }

    /// Flips a stone of `colour` at `p` in the hash and the bitboards.
    #[inline]
    fn toggle_stone(&mut self, p: usize, colour: u8) {
        let c = colour as usize - 1;
        self.hash ^= STONE_KEYS[c][p];
        self.bits[c * self.words + p / 64] ^= 1 << (p % 64);
    }

    fn push_empty(&mut self, p: usize) {
        self.empty_pos[p] = self.empties.len() as u16;
        self.empties.push(p as u16);
    }

    fn remove_empty(&mut self, p: usize) {
        let i = self.empty_pos[p] as usize;
        let last = self.empties.pop().expect("an empty point is listed");
        if last as usize != p {
            self.empties[i] = last;
            self.empty_pos[last as usize] = i as u16;
        }
    }
}

impl Clone for Board {
    fn clone(&self) -> Self {
        Board {
            n: self.n,
            w: self.w,
            colour: self.colour.clone(),
            chain: self.chain.clone(),
            next: self.next.clone(),
            info: self.info.clone(),
            empties: with_room(&self.empties, self.n * self.n),
            empty_pos: self.empty_pos.clone(),
            bits: self.bits.clone(),
            words: self.words,
            hash: self.hash,
            captures: self.captures,
        }
    }

    fn clone_from(&mut self, src: &Self) {
        self.n = src.n;
        self.w = src.w;
        self.colour.clone_from(&src.colour);
        self.chain.clone_from(&src.chain);
        self.next.clone_from(&src.next);
        self.info.clone_from(&src.info);
        self.empties.clone_from(&src.empties);
        self.empty_pos.clone_from(&src.empty_pos);
        self.bits.clone_from(&src.bits);
        self.words = src.words;
        self.hash = src.hash;
        self.captures = src.captures;
    }
}

/// A copy of `items` with room for `capacity`, so later pushes never reallocate.
pub(crate) fn with_room<T: Copy>(items: &[T], capacity: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(capacity.max(items.len()));
    v.extend_from_slice(items);
    v
}
