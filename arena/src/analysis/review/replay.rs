//! A recorded game read back: who moved when, and the positions its moves lead to.

use rzero_engine::{Action, Game};

use crate::analysis::error::AnalysisError;
use crate::formats::records::{GameRecord, Side};

/// The mover of the 0-based `ply` of `record`.
pub(super) fn mover(record: &GameRecord, ply: usize) -> Side {
    match (record.first_mover, ply % 2) {
        (first, 0) => first,
        (Side::A, _) => Side::B,
        (Side::B, _) => Side::A,
    }
}

pub(super) fn name(record: &GameRecord, side: Side) -> &str {
    match side {
        Side::A => &record.player_a,
        Side::B => &record.player_b,
    }
}

/// The action of the 0-based `ply` of `record` in `game`, the position before it.
pub(super) fn parse_move<G: Game>(
    game: &G,
    record: &GameRecord,
    ply: usize,
) -> Result<Action, AnalysisError> {
    let (id, index, text) = (&record.match_id, record.game_index, &record.moves[ply]);
    let at = format!("{id} game {index} ply {}", ply + 1);
    if game.status().is_over() {
        return Err(AnalysisError::AfterEnd { at });
    }
    let action = game
        .parse_action(text)
        .map_err(|source| AnalysisError::Notation {
            at: at.clone(),
            source,
        })?;
    match game.is_legal(action) {
        true => Ok(action),
        false => Err(AnalysisError::Illegal {
            at,
            text: text.clone(),
        }),
    }
}

/// The position after the first `plies` moves of `record`.
pub(super) fn replay<G: Game + Default>(
    record: &GameRecord,
    plies: usize,
) -> Result<G, AnalysisError> {
    let mut game = G::default();
    for ply in 0..plies.min(record.moves.len()) {
        game.play(parse_move(&game, record, ply)?);
    }
    Ok(game)
}
