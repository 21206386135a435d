//! Which games a match consists of: pairings, colours, openings and game numbers.
//!
//! Game `g` of pairing `p` (of `P`) has index `g * P + p`, so adding games to a match later
//! keeps the numbers of the games already played (a resumed match with a larger `--games` plays
//! only the new ones). Games come in pairs: in game `2k` the pairing's first player moves first,
//! in `2k + 1` the second, and both play random opening `k`.

/// How the players of a match meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Every player against every other.
    RoundRobin,
    /// The first player against each of the others.
    Gauntlet,
}

/// The pairings (indices into the player list) of `n` players.
pub fn pairings(n: usize, format: Format) -> Vec<(usize, usize)> {
    match format {
        Format::Gauntlet => (1..n).map(|j| (0, j)).collect(),
        Format::RoundRobin => (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect(),
    }
}

/// One game of a match.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Job {
    /// Index of the game in the match.
    pub index: u64,
    /// The pairing's first player (`player_a` of the record).
    pub a: usize,
    /// The pairing's second player.
    pub b: usize,
    /// Whether `a` moves first.
    pub a_first: bool,
    /// Which random opening the game starts from (shared by the two games of a pair).
    pub opening: u64,
}

/// The games of `games` rounds over `pairings`, in index order.
pub fn jobs(pairings: &[(usize, usize)], games: u64) -> Vec<Job> {
    let p = pairings.len() as u64;
    (0..games)
        .flat_map(|g| {
            pairings.iter().enumerate().map(move |(i, &(a, b))| Job {
                index: g * p + i as u64,
                a,
                b,
                a_first: g % 2 == 0,
                opening: g / 2,
            })
        })
        .collect()
}

/// The pair a game index belongs to, as (pairing, round pair): its two games share it.
pub fn pair_of(index: u64, pairings: usize) -> (u64, u64) {
    let p = pairings.max(1) as u64;
    (index % p, index / p / 2)
}

/// SplitMix64 of `a` and `b`: independent seeds from a base seed and a number.
pub fn mix(a: u64, b: u64) -> u64 {
    let mut z = a ^ b
        .wrapping_add(0x9e37_79b9_7f4a_7c15)
        .wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
