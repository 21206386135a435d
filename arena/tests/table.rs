//! The ratings table rendered for the Laskos three-engine data.

use crate::common;

use rzero_arena::formats::table::render;
use rzero_arena::statistics::elo::{EloOptions, fit_ratings};

#[test]
fn laskos_table_lists_players_strongest_first() {
    let options = EloOptions {
        anchor: Some("Strelka".into()),
        ..EloOptions::default()
    };
    let text = render(&fit_ratings(&common::laskos(), &options).unwrap());
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].contains("Player") && lines[0].contains("LOS"),
        "{text}"
    );
    // Houdini 42 W / 15 D / 3 L of 60 = 82.5%; Strelka 21/18/21 = 50%; Komodo 3/15/42 = 17.5%.
    let rows = [
        ["1", "Houdini", "+190.8", "60", "82.5%", "42/15/3"],
        ["2", "Strelka", "+0.0", "60", "50.0%", "21/18/21"],
        ["3", "Komodo", "-190.8", "60", "17.5%", "3/15/42"],
    ];
    for (line, want) in lines[1..4].iter().zip(rows) {
        let cells: Vec<&str> = line.split_whitespace().collect();
        for cell in want {
            assert!(
                cells.contains(&cell),
                "{cell:?} missing from {line:?}\n{text}"
            );
        }
    }
    assert!(
        lines[3].trim_end().ends_with('-'),
        "last player has no LOS: {text}"
    );
    assert!(text.contains("Strelka (fixed at 0)"), "{text}");
    assert!(!text.contains("virtual draws"), "{text}");
}
