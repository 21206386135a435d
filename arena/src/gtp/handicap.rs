//! Fixed handicap stones as the GTP v2 specification lays them out (`fixed_handicap`): on the
//! third line below 13x13 and the fourth from 13x13, corners first, then the sides' middles and
//! the centre; up to 4 stones on 7x7 and on even sizes, up to 9 on odd sizes from 9x9, none below
//! 7x7.

use super::error::GtpError;
use crate::formats::sgf::GTP_COLUMNS;

/// The layout for 2 to 9 stones: (column, row) in 0 (near), 1 (middle), 2 (far) per axis.
const LAYOUT: [&[(u8, u8)]; 8] = [
    &[(0, 0), (2, 2)],
    &[(0, 0), (2, 2), (0, 2)],
    &[(0, 0), (2, 2), (0, 2), (2, 0)],
    &[(0, 0), (2, 2), (0, 2), (2, 0), (1, 1)],
    &[(0, 0), (2, 2), (0, 2), (2, 0), (0, 1), (2, 1)],
    &[(0, 0), (2, 2), (0, 2), (2, 0), (0, 1), (2, 1), (1, 1)],
    &[
        (0, 0),
        (2, 2),
        (0, 2),
        (2, 0),
        (0, 1),
        (2, 1),
        (1, 0),
        (1, 2),
    ],
    &[
        (0, 0),
        (2, 2),
        (0, 2),
        (2, 0),
        (0, 1),
        (2, 1),
        (1, 0),
        (1, 2),
        (1, 1),
    ],
];

/// The most stones `fixed_handicap` places on a `size` board.
pub fn max_fixed(size: usize) -> usize {
    match size {
        s if !(7..=GTP_COLUMNS.len()).contains(&s) => 0,
        s if s == 7 || s % 2 == 0 => 4,
        _ => 9,
    }
}

/// The GTP vertices of `stones` fixed handicap stones on a `size` board.
pub fn fixed_points(size: usize, stones: usize) -> Result<Vec<String>, GtpError> {
    if !(2..=max_fixed(size)).contains(&stones) {
        return Err(GtpError::InvalidStones);
    }
    let line = if size < 13 { 2 } else { 3 };
    let coordinate = |third: u8| match third {
        0 => line,
        1 => (size - 1) / 2,
        _ => size - 1 - line,
    };
    let points = LAYOUT[stones - 2].iter().map(|&(column, row)| {
        let letter = char::from(GTP_COLUMNS[coordinate(column)]);
        format!("{letter}{}", coordinate(row) + 1)
    });
    Ok(points.collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The specification's table for 19x19, and its small-board rules.
    #[test]
    fn layout_follows_the_gtp_specification() {
        let nine = "D4 Q16 D16 Q4 D10 Q10 K4 K16 K10";
        assert_eq!(fixed_points(19, 9).unwrap().join(" "), nine);
        assert_eq!(fixed_points(19, 5).unwrap().join(" "), "D4 Q16 D16 Q4 K10");
        assert_eq!(
            fixed_points(19, 6).unwrap().join(" "),
            "D4 Q16 D16 Q4 D10 Q10"
        );
        assert_eq!(fixed_points(9, 3).unwrap().join(" "), "C3 G7 C7");
        assert_eq!(fixed_points(9, 9).unwrap()[8], "E5");
        assert_eq!(fixed_points(13, 2).unwrap().join(" "), "D4 K10");
        assert_eq!(fixed_points(7, 4).unwrap().join(" "), "C3 E5 C5 E3");
        for (size, stones) in [(7, 5), (8, 5), (10, 9), (9, 10), (6, 2), (19, 1), (19, 0)] {
            assert!(fixed_points(size, stones).is_err(), "{size} {stones}");
        }
    }
}
