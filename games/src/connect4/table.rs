//! The solver's transposition table: a fixed-size array of bounds on position scores.
//!
//! Each slot is one `u64` holding the position's whole 49-bit key, so a lookup never returns
//! another position's bound, and beside it the bound, the column that proved it (tried first when
//! the position is searched again) and the log2 of the nodes the proof took. Slots come in
//! pairs sharing a cache line: the first keeps the costlier of two colliding proofs, the second
//! takes whatever the first rejects, so deep results survive the flood of shallow ones.

/// Bits of a position key.
const KEY_BITS: u32 = 49;
/// Scores lie in `-MAX_SCORE..=MAX_SCORE` (at most 21 stones left to either side).
const MAX_SCORE: i32 = 21;
/// Number of distinct scores, hence the offset of lower-bound codes.
const SPAN: i32 = 2 * MAX_SCORE + 1;

/// Slot layout, from the low bits: the bound code (7 bits, never 0), the best
/// column plus one (3 bits, 0 for none), the work (5 bits), the key.
const CODE_BITS: u32 = 7;
const MOVE_SHIFT: u32 = CODE_BITS;
const WORK_SHIFT: u32 = MOVE_SHIFT + 3;
const KEY_SHIFT: u32 = WORK_SHIFT + 5;
const _: () = assert!(KEY_SHIFT + KEY_BITS == 64);

/// The smallest and largest supported `log2` of the slot count (2^30 slots take 8 GiB).
pub(super) const MIN_LOG2: u32 = 10;
pub(super) const MAX_LOG2: u32 = 30;

/// A bound on a position's exact score.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Bound {
    /// The score is at least this.
    Lower(i32),
    /// The score is at most this.
    Upper(i32),
}

/// What the table knows of a position.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) struct Entry {
    /// A bound on its score.
    pub bound: Bound,
    /// The column that proved the bound (the cutoff move of a lower bound), if any.
    pub best: Option<usize>,
}

/// Fixed-size table of two-slot buckets.
pub(super) struct Table {
    slots: Vec<u64>,
    /// Mask of a bucket's first slot index.
    mask: usize,
}

impl Table {
    /// A table of `2^log2` slots (8 bytes each), `log2` clamped to `MIN_LOG2..=MAX_LOG2`.
    pub fn new(log2: u32) -> Table {
        let log2 = log2.clamp(MIN_LOG2, MAX_LOG2);
        let slots = vec![0; 1 << log2];
        advise_huge_pages(&slots);
        Table {
            slots,
            mask: (1 << log2) - 2,
        }
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Empties every slot.
    pub fn clear(&mut self) {
        self.slots.fill(0);
    }

    /// What is stored for `key`, if anything.
    pub fn get(&self, key: u64) -> Option<Entry> {
        let i = self.bucket(key);
        // An empty slot holds key 0, which no position has.
        let slot = *self.slots[i..i + 2]
            .iter()
            .find(|&&s| s >> KEY_SHIFT == key)?;
        let code = (slot & ((1 << CODE_BITS) - 1)) as i32;
        let bound = if code > SPAN {
            Bound::Lower(code - SPAN - 1 - MAX_SCORE)
        } else {
            Bound::Upper(code - 1 - MAX_SCORE)
        };
        let best = ((slot >> MOVE_SHIFT) & 7) as usize;
        Some(Entry {
            bound,
            best: best.checked_sub(1),
        })
    }

    /// Stores `bound` and the column `best` that proved it for `key`, a proof of `nodes` nodes.
    /// It replaces the key's older entry, else the cheaper proof of the bucket's first slot, else
    /// the second slot.
    pub fn put(&mut self, key: u64, bound: Bound, best: Option<usize>, nodes: u64) {
        let code = match bound {
            Bound::Upper(score) => score + MAX_SCORE + 1,
            Bound::Lower(score) => score + MAX_SCORE + 1 + SPAN,
        };
        debug_assert!((1..1 << CODE_BITS).contains(&code), "score out of range");
        let work = u64::from((u64::BITS - nodes.leading_zeros()).min(31));
        let slot = key << KEY_SHIFT
            | work << WORK_SHIFT
            | best.map_or(0, |c| c as u64 + 1) << MOVE_SHIFT
            | code as u64;
        let i = self.bucket(key);
        let first = self.slots[i];
        let keep_first = first >> KEY_SHIFT != key && (first >> WORK_SHIFT) & 31 > work;
        self.slots[i + usize::from(keep_first)] = slot;
    }

    /// Starts loading the bucket of `key` into the cache: the lookup that follows will not wait
    /// for memory as long (buckets are scattered over a table much larger than the caches).
    pub fn prefetch(&self, key: u64) {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
            let slot: *const u64 = &self.slots[self.bucket(key)];
            // SAFETY: SSE is in every x86_64 CPU, and a prefetch is a hint that cannot fault.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(slot.cast()) };
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = key;
    }

    /// Index of the first slot of `key`'s bucket.
    fn bucket(&self, key: u64) -> usize {
        // Fibonacci hashing: the high bits of the product depend on every key bit.
        (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 32) as usize & self.mask
    }
}

/// Asks Linux to back the table with 2 MiB pages where it can. Probes land all over the table,
/// so with 4 KiB pages nearly every one also misses the TLB, which costs more than the cache
/// miss itself (page walks are especially slow in a virtual machine). The slots are still
/// untouched zero pages (a large `vec![0; n]` is mapped, not written), so the pages allocated on
/// first touch will be huge ones. A hint only: failure changes nothing but speed.
fn advise_huge_pages(slots: &[u64]) {
    #[cfg(target_os = "linux")]
    {
        const HUGE_PAGE: usize = 2 << 20;
        const MADV_HUGEPAGE: i32 = 14;
        unsafe extern "C" {
            fn madvise(addr: *mut u8, len: usize, advice: i32) -> i32;
        }
        let start = slots.as_ptr() as usize;
        let end = start + size_of_val(slots);
        let first = start.next_multiple_of(HUGE_PAGE);
        let last = end / HUGE_PAGE * HUGE_PAGE;
        if first < last {
            // SAFETY: the range lies inside the slots' allocation, and MADV_HUGEPAGE changes how
            // memory is backed, never its contents.
            unsafe { madvise(first as *mut u8, last - first, MADV_HUGEPAGE) };
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = slots;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_round_trip_and_keys_are_checked() {
        let mut table = Table::new(MIN_LOG2);
        for score in -MAX_SCORE..=MAX_SCORE {
            let key = (score + 100) as u64 * 0x123_4567_89AB;
            let best = Some((score + MAX_SCORE) as usize % 7);
            table.put(key, Bound::Lower(score), best, 5);
            let lower = Entry {
                bound: Bound::Lower(score),
                best,
            };
            assert_eq!(table.get(key), Some(lower));
            table.put(key, Bound::Upper(score), None, 5);
            let upper = Entry {
                bound: Bound::Upper(score),
                best: None,
            };
            assert_eq!(table.get(key), Some(upper));
            assert_eq!(table.get(key + 1), None);
        }
        table.clear();
        assert_eq!(table.get(100 * 0x123_4567_89AB), None);
    }

    #[test]
    fn a_costly_proof_survives_a_cheap_collision() {
        let mut table = Table::new(MIN_LOG2);
        let key = 0x1_2345_6789;
        let bucket = table.bucket(key);
        let others: Vec<u64> = (1..)
            .map(|k| key + k)
            .filter(|&k| table.bucket(k) == bucket)
            .take(3)
            .collect();
        table.put(key, Bound::Lower(3), Some(2), 1 << 20);
        for &other in &others {
            table.put(other, Bound::Upper(0), None, 10);
        }
        assert_eq!(table.get(key).unwrap().bound, Bound::Lower(3));
        assert_eq!(table.get(others[2]).unwrap().bound, Bound::Upper(0));
        assert_eq!(table.get(others[0]), None);
    }
}
