//! Hand-built Go positions for the tests (`mod go_support;`).

use rzero_engine::Game;
use rzero_games::go::{Go, GoConfig};

/// The position of `rows` (top row first: `X` Black, `O` White, `.` empty) under `komi`, its
/// stones placed alternately with passes between (each must be legal).
pub fn position(rows: &[&str], komi: f32) -> Go {
    let size = rows.len();
    let mut go = Go::new(GoConfig {
        komi,
        ..GoConfig::with_size(size)
    });
    let mut stones: [Vec<usize>; 2] = Default::default();
    for (r, row) in rows.iter().enumerate() {
        for (c, cell) in row.split_whitespace().enumerate() {
            let action = (size - 1 - r) * size + c;
            match cell {
                "X" => stones[0].push(action),
                "O" => stones[1].push(action),
                _ => {}
            }
        }
    }
    stones.iter_mut().for_each(|s| s.reverse());
    while stones.iter().any(|s| !s.is_empty()) {
        let action = stones[go.to_move().index()]
            .pop()
            .unwrap_or(go.pass_action());
        assert!(go.is_legal(action), "{go}");
        go.play(action);
    }
    go
}
