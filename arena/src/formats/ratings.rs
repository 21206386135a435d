//! Ratings of the games in results files, the same way for a live match and `arena ratings`.
//!
//! Games are rated in a canonical order (matches in order of first appearance, games by index
//! within a match), so the anchor, the first player met, is the same however concurrent games
//! finished: the first listed player of the first match.

use std::collections::HashMap;

use crate::formats::records::{GameRecord, pairwise};
use crate::formats::table::render;
use crate::statistics::elo::{EloOptions, Ratings, fit_ratings};

/// `records` in canonical order: by match (first appearance), then by game index.
pub fn canonical_order(records: &[GameRecord]) -> Vec<&GameRecord> {
    let mut first_seen: HashMap<&str, usize> = HashMap::new();
    for r in records {
        let next = first_seen.len();
        first_seen.entry(r.match_id.as_str()).or_insert(next);
    }
    let mut ordered: Vec<&GameRecord> = records.iter().collect();
    ordered.sort_by_key(|r| (first_seen[r.match_id.as_str()], r.game_index));
    ordered
}

/// Maximum-likelihood ratings of `records`, anchored at `anchor` (default: the first player
/// in canonical order).
pub fn rate(records: &[GameRecord], anchor: Option<&str>) -> Result<Ratings, String> {
    let ordered: Vec<GameRecord> = canonical_order(records).into_iter().cloned().collect();
    let pairs = pairwise(&ordered).map_err(|e| e.to_string())?;
    let options = EloOptions {
        anchor: anchor.map(str::to_string),
        ..EloOptions::default()
    };
    fit_ratings(&pairs, &options).map_err(|e| e.to_string())
}

/// The ratings table of `records` (see [`rate`]).
pub fn ratings_table(records: &[GameRecord], anchor: Option<&str>) -> Result<String, String> {
    rate(records, anchor).map(|r| render(&r))
}
