//! `arena review` on games whose mistakes are textbook facts: answering tic-tac-toe's centre
//! opening on an edge loses, and a connect-four player with three stacked stones who plays
//! elsewhere hands the win to an opponent with three of its own. The split by opening rests on
//! the same facts: the edge reply loses, the corner reply draws.

use rzero_arena::analysis::review::{
    OpeningSplit, PlayerReview, report, review_records, split_records, split_report,
};
use rzero_arena::formats::records::{EndReason, GameRecord, Outcome, Side};
use rzero_games::connect4::Outcome as Class;

/// `x` (player a) moving first against `o`: `moves` (the first `opening` of them forced) ending
/// in `outcome`.
fn record(game: &str, opening: usize, moves: &[&str], outcome: Outcome) -> GameRecord {
    let strings = |v: &[&str]| v.iter().map(|s| s.to_string()).collect();
    GameRecord {
        match_id: "m".into(),
        game_index: 0,
        game: game.into(),
        config: serde_json::json!({}),
        player_a: "x".into(),
        player_b: "o".into(),
        first_mover: Side::A,
        opening: strings(&moves[..opening]),
        moves: strings(moves),
        outcome,
        score_a: outcome.score_for_a(Side::A),
        reason: EndReason::Normal,
        seconds_per_move: None,
        counts: None,
    }
}

/// X takes the centre, O an edge (a loss), and X forks: a1 threatens c3, a3 then a2 and c1.
const EDGE_REPLY: [&str; 7] = ["b2", "b1", "a1", "c3", "a3", "a2", "c1"];

fn player<'a>(players: &'a [PlayerReview], name: &str) -> &'a PlayerReview {
    players.iter().find(|p| p.player == name).unwrap()
}

#[test]
fn the_edge_reply_to_the_centre_is_the_only_mistake_of_a_tictactoe_game() {
    let games = [record("tictactoe", 0, &EDGE_REPLY, Outcome::FirstMoverWin)];
    let review = review_records(&games, None, false).unwrap();
    let (x, o) = (player(&review.players, "x"), player(&review.players, "o"));
    assert_eq!((x.games, x.losses, x.judged, x.total()), (1, 0, 4, 0));
    assert_eq!((o.losses, o.thrown, o.judged), (1, 1, 3));
    assert_eq!((o.mistakes, o.first_plies.clone()), ([0, 0, 1], vec![2]));
    let m = &review.mistakes[0];
    assert_eq!(
        (m.ply, m.played.as_str(), m.kept, m.got),
        (2, "b1", Class::Draw, Class::Loss)
    );
    assert_eq!(m.best, ["a1", "c1", "a3", "c3"]);
    let text = report(&review, 5);
    assert!(
        text.contains("1x  o  ply 2  after b2: played b1 (Draw -> Loss), best a1 c1 a3 c3"),
        "{text}"
    );
}

#[test]
fn opening_plies_and_plies_before_from_ply_are_not_judged() {
    let opened = record("tictactoe", 2, &EDGE_REPLY, Outcome::FirstMoverWin);
    let played = record("tictactoe", 0, &EDGE_REPLY, Outcome::FirstMoverWin);
    for review in [
        review_records(&[opened], None, false).unwrap(),
        review_records(&[played], Some(3), false).unwrap(),
    ] {
        let o = player(&review.players, "o");
        assert_eq!((o.losses, o.thrown, o.judged, o.total()), (1, 0, 2, 0));
        assert_eq!(player(&review.players, "x").judged, 3);
    }
}

#[test]
fn playing_beside_a_connect4_threat_throws_the_win_away() {
    let moves = ["1", "2", "1", "2", "1", "2", "3", "2"];
    let games = [record("connect4", 0, &moves, Outcome::SecondMoverWin)];
    let review = review_records(&games, None, false).unwrap();
    let (x, o) = (player(&review.players, "x"), player(&review.players, "o"));
    assert_eq!(
        (x.losses, x.thrown, x.judged, x.mistakes),
        (1, 1, 1, [0, 1, 0])
    );
    assert_eq!((o.losses, o.judged, o.total()), (0, 1, 0));
    let m = &review.mistakes[0];
    assert_eq!(
        (m.ply, m.kept, m.got, m.best.clone()),
        (7, Class::Win, Class::Loss, vec!["1".to_string()])
    );
}

#[test]
fn unjudgeable_results_are_refused_with_a_reason() {
    let ttt = record("tictactoe", 0, &EDGE_REPLY, Outcome::FirstMoverWin);
    let go = record("go", 0, &["d4"], Outcome::Draw);
    let bad = record("tictactoe", 0, &["b2", "b2"], Outcome::Draw);
    let late = record(
        "tictactoe",
        0,
        &[&EDGE_REPLY[..], &["b3"]].concat(),
        Outcome::Draw,
    );
    let cases: [(&[GameRecord], &str); 5] = [
        (&[], "no games"),
        (&[ttt.clone(), go.clone()], "mix games"),
        (&[go], "needs a solved game"),
        (&[bad], "m game 0 ply 2: illegal move b2"),
        (&[late], "ply 8: move after the end"),
    ];
    for (records, want) in cases {
        let err = review_records(records, None, false)
            .unwrap_err()
            .to_string();
        assert!(err.contains(want), "{err} lacks {want}");
    }
}

/// X takes the centre, O a corner (a draw), and both hold the draw to a full board.
const CORNER_REPLY: [&str; 9] = ["b2", "a1", "c1", "a3", "a2", "c2", "b3", "b1", "c3"];

/// `record` with the other player moving first.
fn swapped(mut r: GameRecord) -> GameRecord {
    r.first_mover = Side::B;
    r.score_a = r.outcome.score_for_a(Side::B);
    r
}

fn split<'a>(splits: &'a [OpeningSplit], name: &str) -> &'a OpeningSplit {
    splits.iter().find(|s| s.player == name).unwrap()
}

#[test]
fn scores_split_by_what_the_tictactoe_opening_handed_each_player() {
    let edge = record("tictactoe", 2, &EDGE_REPLY, Outcome::FirstMoverWin);
    let corner = record("tictactoe", 2, &CORNER_REPLY, Outcome::Draw);
    let unopened = record("tictactoe", 0, &CORNER_REPLY, Outcome::Draw);
    let games = [edge.clone(), swapped(edge), corner, unopened];
    let splits = split_records(&games, false).unwrap();
    for name in ["x", "o"] {
        let s = split(&splits, name);
        assert_eq!((s.games, s.points), ([1, 1, 1], [1.0, 0.5, 0.0]), "{name}");
    }
    let text = split_report(&splits);
    assert!(
        text.contains("1  100.0%         1   50.0%         1    0.0%"),
        "{text}"
    );
}

#[test]
fn a_connect4_player_that_misses_its_win_scores_nothing_from_a_won_opening() {
    let moves = ["1", "2", "1", "2", "1", "2", "3", "2"];
    let games = [record("connect4", 6, &moves, Outcome::SecondMoverWin)];
    let splits = split_records(&games, false).unwrap();
    let (x, o) = (split(&splits, "x"), split(&splits, "o"));
    assert_eq!((x.games, x.points), ([1, 0, 0], [0.0; 3]));
    assert_eq!((o.games, o.points), ([0, 0, 1], [0.0, 0.0, 1.0]));
}

#[test]
fn a_split_needs_games_with_openings() {
    let games = [record("tictactoe", 0, &EDGE_REPLY, Outcome::FirstMoverWin)];
    let err = split_records(&games, false).unwrap_err().to_string();
    assert!(err.contains("no random opening plies"), "{err}");
    let go = [record("go", 1, &["d4"], Outcome::Draw)];
    assert!(
        split_records(&go, false)
            .unwrap_err()
            .to_string()
            .contains("needs a solved game")
    );
}
