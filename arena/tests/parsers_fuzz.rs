//! `arena`'s parsers of outside input fed arbitrary text and bytes: player specs, `--sprt`,
//! pairwise CSV, results files (JSON lines) and the game configs they name, and the SGF writer fed
//! arbitrary moves and names. An error or a value, never a panic; a failed read writes nothing.
//!
//! rzero writes SGF but has no SGF reader yet, so there is no SGF parser to feed.

use std::collections::BTreeMap;
use std::path::Path;

use proptest::prelude::*;
use rzero_arena::formats::records::{EndReason, GameRecord, Outcome, Side, read_all};
use rzero_arena::formats::sgf::{GoGame, write_go};
use rzero_arena::games;
use rzero_arena::matches::SprtOptions;
use rzero_arena::spec::PlayerSpec;
use rzero_arena::statistics::elo::parse_pairwise_csv;
use rzero_games::go::GoConfig;

/// Arbitrary bytes read lossily, arbitrary characters, or text made of a spec's own pieces.
fn text() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::collection::vec(any::<u8>(), 0..40)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        any::<String>(),
        "(random|mcts|az|solver|td|gtp|human)?(:[a-z=0-9.,:/ -]{0,24})?",
        "(sims|c|rollouts|time|seed|search|batch|fpu|sym)=[-0-9.e+a-z]{0,8}(,[a-z]{1,6}=[-0-9.]{0,6}){0,3}",
    ]
}

/// Every file below `dir`, with its contents.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        files.insert(path.display().to_string(), std::fs::read(&path).unwrap());
    }
    files
}

/// A results line as matches write it, to damage.
fn record() -> Vec<u8> {
    let record = GameRecord {
        match_id: "m".into(),
        game_index: 0,
        game: "go".into(),
        config: serde_json::to_value(GoConfig::with_size(5)).unwrap(),
        player_a: "random".into(),
        player_b: "mcts".into(),
        first_mover: Side::A,
        opening: vec![],
        moves: vec!["C3".into(), "pass".into(), "pass".into()],
        outcome: Outcome::FirstMoverWin,
        score_a: 1.0,
        reason: EndReason::Normal,
        seconds_per_move: Some(0.5),
        counts: None,
    };
    serde_json::to_vec(&record).unwrap()
}

/// A results line with some bytes replaced, cut short.
fn damaged_record() -> impl Strategy<Value = Vec<u8>> {
    let edits = prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 0..4);
    (edits, any::<prop::sample::Index>()).prop_map(|(edits, keep)| {
        let mut bytes = record();
        bytes.truncate(keep.index(bytes.len() + 1));
        for (at, byte) in edits {
            if !bytes.is_empty() {
                let at = at.index(bytes.len());
                bytes[at] = byte;
            }
        }
        bytes
    })
}

/// The (name, value) properties of SGF text, unescaping `\` in values: enough to check what the
/// writer escaped.
fn properties(sgf: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let (mut name, mut chars, mut in_name) = (String::new(), sgf.chars(), false);
    while let Some(c) = chars.next() {
        match c {
            '[' => {
                let mut value = String::new();
                while let Some(v) = chars.next() {
                    match v {
                        '\\' => value.extend(chars.next()),
                        ']' => break,
                        v => value.push(v),
                    }
                }
                out.push((name.clone(), value));
                in_name = false;
            }
            c if c.is_ascii_uppercase() => {
                if !in_name {
                    name.clear();
                }
                name.push(c);
                in_name = true;
            }
            _ => {
                name.clear();
                in_name = false;
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn player_specs_parse_or_fail_in_one_line(text in text()) {
        match text.parse::<PlayerSpec>() {
            Ok(spec) => prop_assert_eq!(spec.text, text.trim()),
            Err(e) => prop_assert!(e.to_string().starts_with("bad player '")),
        }
    }

    #[test]
    fn sprt_and_pairwise_csv_parse_or_fail(text in text(), per_game: bool) {
        if let Ok(sprt) = SprtOptions::parse(&text, per_game) {
            prop_assert_eq!(sprt.per_game, per_game);
        }
        let csv = format!("player_a,player_b,a_wins,draws,a_losses\n{text}\n");
        if let Ok(pairs) = parse_pairwise_csv(&csv) {
            prop_assert!(pairs.len() <= csv.lines().count());
        }
    }

    #[test]
    fn results_files_read_or_fail_and_write_nothing(
        lines in prop::collection::vec(
            prop_oneof![damaged_record(), prop::collection::vec(any::<u8>(), 0..60)],
            0..4,
        ),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results.jsonl");
        std::fs::write(&path, lines.join(&b'\n')).unwrap();
        let before = snapshot(dir.path());
        if let Ok(report) = read_all(&path) {
            for r in &report.records {
                // A record may name any game config: building it fails or works, never panics.
                let _ = games::from_config(&r.game, &r.config);
            }
        }
        prop_assert_eq!(snapshot(dir.path()), before);
    }

    #[test]
    fn sgf_is_written_with_every_move_and_name_intact_or_refused(
        size in 0usize..30,
        komi in prop_oneof![any::<f64>(), -100.0..100.0f64],
        names in (text(), text(), text()),
        moves in prop::collection::vec(prop_oneof!["[a-zA-Z][0-9]{1,2}", "pass", text()], 0..6),
    ) {
        let (black, white, result) = (&names.0, &names.1, &names.2);
        let game = GoGame { size, komi, rules: "Chinese", black, white, result, moves: &moves };
        let Ok(sgf) = write_go(&game) else { return Ok(()) };
        let props = properties(&sgf);
        let get = |name: &str| props.iter().find(|(n, _)| n == name).map(|(_, v)| v.as_str());
        prop_assert_eq!(get("PB"), Some(black.as_str()), "{}", sgf);
        prop_assert_eq!(get("PW"), Some(white.as_str()));
        prop_assert_eq!(get("RE"), Some(result.as_str()));
        let played = props.iter().filter(|(n, _)| n == "B" || n == "W").count();
        prop_assert_eq!(played, moves.len(), "{}", sgf);
    }
}
