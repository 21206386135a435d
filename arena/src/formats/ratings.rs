//! Ratings of the games in results files, the same way for a live match and `arena ratings`.
//!
//! Games are rated in a canonical order (matches in order of first appearance, games by index
//! within a match), so the anchor, the first player met, is the same however concurrent games
//! finished: the first listed player of the first match.

use std::collections::HashMap;

use crate::formats::records::{GameRecord, RecordError, pairwise};
use crate::formats::table::render;
use crate::statistics::elo::{EloError, EloOptions, Ratings, fit_ratings};

/// Why records cannot be rated.
#[derive(Debug, thiserror::Error)]
pub enum RatingsError {
    /// Records that do not tally.
    #[error(transparent)]
    Records(#[from] RecordError),
    /// Results the fit cannot rate.
    #[error(transparent)]
    Elo(#[from] EloError),
}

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
pub fn rate(records: &[GameRecord], anchor: Option<&str>) -> Result<Ratings, RatingsError> {
    let ordered: Vec<GameRecord> = canonical_order(records).into_iter().cloned().collect();
    let pairs = pairwise(&ordered)?;
    let options = EloOptions {
        anchor: anchor.map(str::to_string),
        ..EloOptions::default()
    };
    Ok(fit_ratings(&pairs, &options)?)
}

/// The ratings table of `records` (see [`rate`]).
pub fn ratings_table(records: &[GameRecord], anchor: Option<&str>) -> Result<String, RatingsError> {
    rate(records, anchor).map(|r| render(&r))
}
