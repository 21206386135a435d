//! The network input, AlphaGo Zero style: for each of the last `history` positions, the stones of
//! the side to move and the opponent's, then a plane of ones when Black is to move. KataGo's
//! extra inputs follow when [`GoInputs`] asks for them: liberty planes, then a komi plane.

use super::board::{BLACK, Board, EMPTY, WHITE};
use super::config::{GoConfig, GoInputs};
use super::history::PastBoards;

/// Liberty classes of the liberty planes: chains of 1, 2, and 3 or more liberties.
const LIBERTY_CLASSES: usize = 3;

/// The number of planes [`encode`] writes for `config`.
pub(crate) fn planes(config: &GoConfig) -> usize {
    let GoInputs {
        komi, liberties, ..
    } = config.inputs;
    2 * config.history + 1 + 2 * LIBERTY_CLASSES * usize::from(liberties) + usize::from(komi)
}

/// Writes [`planes`] planes of `n * n` into `out`, row 0 = rank 1. `mover` is 0 when Black
/// is to move, 1 when White is.
pub(crate) fn encode(
    board: &Board,
    past: &PastBoards,
    config: &GoConfig,
    mover: usize,
    out: &mut [f32],
) {
    let cells = board.size() * board.size();
    let history = config.history;
    let out = &mut out[..planes(config) * cells];
    out.fill(0.0);
    for t in 0..history {
        let bits = if t == 0 {
            Some(board.bits())
        } else {
            past.get(t)
        };
        let Some(bits) = bits else { break };
        let words = board.words();
        for (k, side) in [mover, 1 - mover].into_iter().enumerate() {
            let plane = &mut out[(2 * t + k) * cells..(2 * t + k + 1) * cells];
            write_stones(board, &bits[side * words..(side + 1) * words], plane);
        }
    }
    let mut next = 2 * history;
    if mover == 0 {
        out[next * cells..(next + 1) * cells].fill(1.0);
    }
    next += 1;
    if config.inputs.liberties {
        let planes = 2 * LIBERTY_CLASSES;
        write_liberties(
            board,
            mover,
            &mut out[next * cells..(next + planes) * cells],
        );
        next += planes;
    }
    if config.inputs.komi {
        let own = if mover == 0 {
            -config.komi
        } else {
            config.komi
        };
        out[next * cells..].fill(own / board.size() as f32);
    }
}

/// Sets `plane[row * n + col]` to 1 wherever `bits` (a padded bitboard) has a stone.
fn write_stones(board: &Board, bits: &[u64], plane: &mut [f32]) {
    let n = board.size();
    for row in 0..n {
        for col in 0..n {
            let p = board.point_at(row, col);
            if bits[p / 64] >> (p % 64) & 1 != 0 {
                plane[row * n + col] = 1.0;
            }
        }
    }
}

/// Writes the six liberty planes: plane `side * 3 + class` marks the stones of `side` (0: the
/// mover, 1: the opponent) whose chain has `class + 1` liberties (the last class: or more).
fn write_liberties(board: &Board, mover: usize, out: &mut [f32]) {
    let n = board.size();
    let cells = n * n;
    let colours = if mover == 0 {
        [BLACK, WHITE]
    } else {
        [WHITE, BLACK]
    };
    // Each chain's count, found once at its root: 0 means not counted yet.
    let mut counted = vec![0u8; board.padded_len()];
    for row in 0..n {
        for col in 0..n {
            let p = board.point_at(row, col);
            let colour = board.colour(p);
            if colour == EMPTY {
                continue;
            }
            let root = usize::from(board.chain_of(p));
            if counted[root] == 0 {
                counted[root] = board.liberties(p, LIBERTY_CLASSES) as u8;
            }
            let side = usize::from(colour != colours[0]);
            let class = usize::from(counted[root]) - 1;
            out[(side * LIBERTY_CLASSES + class) * cells + row * n + col] = 1.0;
        }
    }
}
