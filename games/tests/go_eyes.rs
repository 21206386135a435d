//! True eyes by the diagonal rule, on hand-built positions: the centre, the edge and the corner,
//! false eyes the opponent can cut through, and walls of one chain.

use crate::go_support;

use rzero_engine::{Game, Player};
use rzero_games::go::Go;

/// The position of `rows` (see `go_support`), then `to_move` to move (the other side passing).
fn position(rows: &[&str], to_move: Player) -> Go {
    let mut go = go_support::position(rows, 7.5);
    if go.to_move() != to_move {
        go.play(go.pass_action());
    }
    go
}

fn fills(go: &Go, vertex: &str) -> bool {
    let action = go.parse_action(vertex).unwrap();
    assert!(go.is_legal(action), "{vertex} is legal\n{go}");
    go.fills_own_eye(action)
}

#[test]
fn an_eye_walled_by_one_chain_is_true() {
    let rows = [
        ". . . . .",
        ". X X X .",
        ". X . X .",
        ". X X X .",
        ". . . . .",
    ];
    assert!(fills(&position(&rows, Player::First), "C3"));
    // Not White's eye (where White may not even play), and no other point is Black's.
    let white = position(&rows, Player::Second);
    assert!(!white.fills_own_eye(white.parse_action("C3").unwrap()));
    let black = position(&rows, Player::First);
    for v in ["A1", "B5", "C5", "E3", "A3"] {
        assert!(!fills(&black, v), "{v}");
    }
}

#[test]
fn in_the_centre_one_opposing_diagonal_is_allowed_two_are_not() {
    let one = [
        ". . . . .",
        ". O X . .",
        ". X . X .",
        ". . X . .",
        ". . . . .",
    ];
    assert!(fills(&position(&one, Player::First), "C3"));
    let two = [
        ". . . . .",
        ". O X . .",
        ". X . X .",
        ". . X O .",
        ". . . . .",
    ];
    assert!(!fills(&position(&two, Player::First), "C3"));
}

#[test]
fn on_the_edge_and_in_the_corner_no_opposing_diagonal_is_allowed() {
    let edge = [
        ". . . . .",
        ". . . . .",
        ". . . . .",
        ". . X . .",
        ". X . X .",
    ];
    assert!(fills(&position(&edge, Player::First), "C1"));
    let cut = [
        ". . . . .",
        ". . . . .",
        ". . . . .",
        ". O X . .",
        ". X . X .",
    ];
    assert!(!fills(&position(&cut, Player::First), "C1"));
    let corner = [
        ". . . . .",
        ". . . . .",
        ". . . . .",
        "X . . . .",
        ". X . . .",
    ];
    assert!(fills(&position(&corner, Player::First), "A1"));
    let corner_cut = [
        ". . . . .",
        ". . . . .",
        ". . . . .",
        "X O . . .",
        ". X . . .",
    ];
    assert!(!fills(&position(&corner_cut, Player::First), "A1"));
}

#[test]
fn a_wall_of_one_chain_makes_a_true_eye_whatever_the_diagonals() {
    // C1's neighbours B1, C2 and D1 are one chain (round by the left edge), so the white stone on
    // the diagonal B2 cannot cut it: filling C1 only takes a liberty from that chain.
    let rows = [
        ". . . . .",
        "X X X . .",
        "X . X . .",
        "X O X X .",
        "X X . X .",
    ];
    let go = position(&rows, Player::First);
    assert!(fills(&go, "C1"));
    // B3 is no eye of Black's: a white stone is next to it.
    assert!(!fills(&go, "B3"));
}

#[test]
fn passes_and_points_next_to_empty_or_opposing_points_are_no_eye_fills() {
    let rows = [
        ". . . . .",
        ". X X X .",
        ". X . O .",
        ". X X X .",
        ". . . . .",
    ];
    let go = position(&rows, Player::First);
    assert!(!fills(&go, "C3"));
    assert!(!go.fills_own_eye(go.pass_action()));
    assert!(!fills(&go, "A5"));
}
