//! SGF output checked against the SGF FF[4] point and escaping rules.

use rzero_arena::formats::sgf::{GoGame, SgfError, sgf_point, write_go};

fn moves(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

#[test]
fn a_small_game_writes_the_expected_text() {
    // 9x9: D4 is column d, row 9-4 = 5 (f); E5 -> ee; C3 -> cg; J9 -> ia; passes are [].
    let list = moves(&["D4", "e5", "C3", "J9", "pass", "PASS"]);
    let game = GoGame {
        size: 9,
        komi: 7.5,
        rules: "Chinese",
        black: "mcts[800]",
        white: r"C:\nets\a",
        result: "B+3.5",
        moves: &list,
    };
    let want = concat!(
        r"(;FF[4]GM[1]SZ[9]KM[7.5]RU[Chinese]PB[mcts[800\]]PW[C:\\nets\\a]RE[B+3.5]",
        ";B[df];W[ee];B[cg];W[ia];B[];W[])"
    );
    assert_eq!(write_go(&game).unwrap(), want);
}

#[test]
fn corners_and_star_points_land_where_go_programs_put_them() {
    // On 19x19 the upper-left 4-4 point D16 is "dd" and the lower-right Q4 is "pp".
    let cases = [
        (19, "A19", "aa"),
        (19, "T19", "sa"),
        (19, "A1", "as"),
        (19, "T1", "ss"),
        (19, "D16", "dd"),
        (19, "Q16", "pd"),
        (19, "D4", "dp"),
        (19, "Q4", "pp"),
        (19, "K10", "jj"),
        (9, "A1", "ai"),
        (9, "J9", "ia"),
        (5, "E1", "ee"),
        (1, "A1", "aa"),
    ];
    for (size, vertex, want) in cases {
        assert_eq!(
            sgf_point(vertex, size).as_deref(),
            Some(want),
            "{vertex} on {size}"
        );
    }
}

#[test]
fn bad_vertices_and_sizes_are_errors() {
    for (size, vertex) in [
        (19, "I5"),
        (9, "K1"),
        (9, "A10"),
        (9, "A0"),
        (9, "A+1"),
        (9, ""),
        (9, "resign"),
    ] {
        assert_eq!(sgf_point(vertex, size), None, "{vertex} on {size}");
    }
    let list = moves(&["D4", "Z1"]);
    let game = GoGame {
        size: 9,
        komi: 0.0,
        rules: "",
        black: "",
        white: "",
        result: "0",
        moves: &list,
    };
    assert_eq!(
        write_go(&game).unwrap_err(),
        SgfError::BadVertex {
            index: 1,
            vertex: "Z1".into(),
            size: 9
        }
    );
    assert_eq!(
        write_go(&GoGame {
            size: 26,
            ..game.clone()
        })
        .unwrap_err(),
        SgfError::BadSize(26)
    );
    assert_eq!(
        write_go(&GoGame {
            size: 0,
            ..game.clone()
        })
        .unwrap_err(),
        SgfError::BadSize(0)
    );
    assert!(matches!(
        write_go(&GoGame {
            komi: f64::NAN,
            ..game
        }),
        Err(SgfError::BadKomi(_))
    ));
}
