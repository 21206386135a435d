//! Dead stones, seki and the score by Monte Carlo ownership: GNU Go's settled random games (no
//! dead stones, scored by GNU Go) keep every stone and GNU Go's score; a stone that cannot live
//! inside the other colour's wall is dead and its point counts for the wall; two groups sharing a
//! liberty that neither can fill live in seki.

use std::fs::File;
use std::io::Read;

use crate::go_support::position;
use flate2::read::GzDecoder;
use rzero_engine::{Game, Player};
use rzero_games::go::{Go, GoConfig, PLAYOUTS};
use serde_json::Value;

/// `B+3.5`, `W+0.5` or `0`, as GNU Go writes a score.
fn score_text(score: f32) -> String {
    match score {
        s if s > 0.0 => format!("B+{s}"),
        s if s < 0.0 => format!("W+{}", -s),
        _ => "0".into(),
    }
}

#[test]
fn settled_random_games_keep_every_stone_and_gnugos_score() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/go/go7x7_positional_superko.jsonl.gz"
    );
    let mut text = String::new();
    File::open(path)
        .and_then(|f| GzDecoder::new(f).read_to_string(&mut text))
        .unwrap();
    for line in text.lines().take(50) {
        let record: Value = serde_json::from_str(line).unwrap();
        let mut go = Go::new(GoConfig {
            komi: record["komi"].as_f64().unwrap() as f32,
            ..GoConfig::with_size(7)
        });
        for m in record["moves"].as_array().unwrap() {
            go.play(go.parse_action(m["vertex"].as_str().unwrap()).unwrap());
        }
        let status = go.estimate_end(PLAYOUTS, 1);
        let game = &record["game"];
        assert!(
            status.dead.is_empty(),
            "game {game}: {:?}\n{go}",
            status.dead
        );
        assert!(
            status.seki.is_empty(),
            "game {game}: {:?}\n{go}",
            status.seki
        );
        let expected = record["gnugo_final_score"].as_str().unwrap();
        assert_eq!(score_text(status.score), expected, "game {game}");
        let stones = (0..49).filter(|&a| go.stone_at(a).is_some()).count();
        assert_eq!(status.alive(&go).len(), stones);
        // Every stone ends its own colour's in every playout.
        for a in 0..49 {
            let own = match go.stone_at(a) {
                Some(Player::First) => 1.0,
                Some(Player::Second) => -1.0,
                None => continue,
            };
            assert_eq!(status.ownership[a], own, "game {game} point {a}");
        }
    }
}

#[test]
fn a_stone_that_cannot_live_is_dead_and_its_point_counts_for_the_wall() {
    // Black's wall has six true eyes; the white stone on C3 has two liberties and no room.
    let rows = [
        ". X . X .",
        "X X X X X",
        "X . O . X",
        "X X X X X",
        ". X . X .",
    ];
    let go = position(&rows, 0.5);
    let c3 = go.parse_action("C3").unwrap();
    // Counted as it stands, the white stone keeps its point and B3 and D3 are neutral.
    assert_eq!(go.score(), 20.5);
    let status = go.estimate_end(PLAYOUTS, 7);
    assert_eq!(status.dead, vec![c3], "{:?}", status.ownership);
    assert!(status.seki.is_empty());
    assert_eq!(status.score, 24.5);
    assert!(status.ownership[c3] > 0.5, "{}", status.ownership[c3]);
    assert_eq!(status.alive(&go).len(), 16);
    // The same seed gives the same estimate.
    assert_eq!(go.estimate_end(PLAYOUTS, 7), status);
}

#[test]
fn a_shared_liberty_neither_side_can_fill_is_seki() {
    // Black's group has one eye (A5), White's one (E5), and they share C3: whoever fills C3
    // puts its own group in atari and loses it, so neither does and both live.
    let rows = [
        ". X X O .",
        "X X X O O",
        "X X . O O",
        "X X X O O",
        "X X X O O",
    ];
    let go = position(&rows, 0.5);
    let status = go.estimate_end(PLAYOUTS, 3);
    assert!(status.dead.is_empty(), "{:?}", status.ownership);
    let stones = (0..25).filter(|&a| go.stone_at(a).is_some()).count();
    assert_eq!(status.seki.len(), stones);
    assert!(status.alive(&go).is_empty());
    // 13 black stones and A5 against 9 white stones and E5; C3 is no one's.
    assert_eq!(status.score, 3.5);
    assert_eq!(status.ownership[go.parse_action("C3").unwrap()], 0.0);
}
