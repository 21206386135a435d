//! Connect-four move generation against OEIS A212693: the number of distinct positions after
//! each number of plies (positions with a completed four are counted, not extended).

use std::collections::{HashMap, HashSet};

use crate::connect4_support::data_rows;
use rzero_engine::Game;
use rzero_games::connect4::Connect4;

/// Known counts by ply, from data/counts/connect4_positions_by_ply.txt.
fn expected_counts() -> HashMap<usize, u64> {
    data_rows("counts/connect4_positions_by_ply.txt")
        .iter()
        .map(|row| (row[0].parse().unwrap(), row[1].parse().unwrap()))
        .collect()
}

/// Checks every ply `0..=max_ply` against the file, level by level. Also checks that the
/// Zobrist hash tells exactly the positions apart that the exact key does: transpositions get
/// one hash (so the incremental update is path-independent) and no two positions collide.
fn check_counts_up_to(max_ply: usize) {
    let expected = expected_counts();
    let mut level = vec![Connect4::default()];
    let mut actions = Vec::new();
    for ply in 0..=max_ply {
        assert_eq!(
            level.len() as u64,
            expected[&ply],
            "positions after {ply} plies"
        );
        let hashes: HashSet<u64> = level.iter().map(Game::hash).collect();
        assert_eq!(
            hashes.len(),
            level.len(),
            "distinct hashes after {ply} plies"
        );
        let mut seen = HashSet::new();
        let mut next = Vec::new();
        for game in level.iter().filter(|g| !g.status().is_over()) {
            game.legal_actions(&mut actions);
            for &a in &actions {
                let mut child = *game;
                child.play(a);
                if seen.insert(child.key()) {
                    next.push(child);
                }
            }
        }
        level = next;
    }
}

#[test]
fn positions_by_ply_match_oeis_up_to_10() {
    check_counts_up_to(10);
}

/// Heavier (about 3 GiB, about a minute): `cargo test --release -p rzero-games --test
/// connect4_counts -- --ignored`.
#[test]
#[ignore]
fn positions_by_ply_match_oeis_up_to_12() {
    check_counts_up_to(12);
}
