//! Go records read from SGF FF\[4\] with the `sgf-parse` crate: the board size, komi, setup
//! stones and the main line's moves, as GTP vertices (see [`super::sgf`] for the coordinates), so
//! it needs no Go implementation. GTP `loadsgf` replays them.

use rzero_engine::Player;
use sgf_parse::go::{Move, Point, Prop, parse};

use super::sgf::{GTP_COLUMNS, SgfError};

/// The board size SGF assumes for Go when `SZ` is absent.
const DEFAULT_SIZE: usize = 19;

/// The properties that change the game, which a malformed value must not let pass unseen.
const CHECKED: [&str; 7] = ["B", "W", "AB", "AW", "AE", "SZ", "KM"];

/// One stone of a record: a setup stone (`AB`, `AW`) or a move (`B`, `W`; `pass` included).
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// Whose stone.
    pub player: Player,
    /// Its GTP vertex, or `pass`.
    pub vertex: String,
    /// A setup stone rather than a move.
    pub setup: bool,
}

/// A Go game as its SGF main line holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct GoRecord {
    /// Board size (`SZ`, 19 if absent).
    pub size: usize,
    /// Komi (`KM`), if given.
    pub komi: Option<f64>,
    /// Setup stones and moves in the record's order (in a node, setup first: Black's, then
    /// White's, each by row from the top, then by column).
    pub stones: Vec<Placement>,
}

impl GoRecord {
    /// The stones up to the position before move `number` (1-based, counting moves only, as
    /// GTP `loadsgf` does); all of them when the record is shorter.
    pub fn before_move(&self, number: usize) -> &[Placement] {
        let mut moves = 0;
        let end = self.stones.iter().position(|stone| {
            moves += usize::from(!stone.setup);
            !stone.setup && moves >= number
        });
        &self.stones[..end.unwrap_or(self.stones.len())]
    }
}

/// Reads the first game of an SGF collection.
pub fn read_go(text: &str) -> Result<GoRecord, SgfError> {
    let roots = parse(text).map_err(|e| SgfError::Parse(e.to_string()))?;
    let root = roots.first().ok_or(SgfError::NoGame)?;
    let size = match root.get_property("SZ") {
        Some(Prop::SZ((w, h))) if w == h => usize::from(*w),
        Some(Prop::SZ((w, h))) => return Err(SgfError::NotSquare(*w, *h)),
        _ => DEFAULT_SIZE,
    };
    if !(1..=GTP_COLUMNS.len()).contains(&size) {
        return Err(SgfError::BadSize(size));
    }
    let komi = match root.get_property("KM") {
        Some(Prop::KM(komi)) if !komi.is_finite() => return Err(SgfError::BadKomi(*komi)),
        Some(Prop::KM(komi)) => Some(*komi),
        _ => None,
    };
    let mut record = GoRecord {
        size,
        komi,
        stones: Vec::new(),
    };
    for node in root.main_variation() {
        let mut setup = Vec::new();
        let mut moves = Vec::new();
        for prop in node.properties() {
            match prop {
                Prop::AB(points) => setup.extend(points.iter().map(|&p| (0, Player::First, p))),
                Prop::AW(points) => setup.extend(points.iter().map(|&p| (1, Player::Second, p))),
                Prop::B(m) => moves.push((Player::First, *m)),
                Prop::W(m) => moves.push((Player::Second, *m)),
                Prop::AE(_) => return Err(SgfError::Unsupported("AE (removed stones)")),
                Prop::Invalid(name, _) if CHECKED.contains(&name.as_str()) => {
                    return Err(SgfError::BadProperty(prop.to_string()));
                }
                _ => {}
            }
        }
        setup.sort_by_key(|&(colour, _, p)| (colour, p.y, p.x));
        for (_, player, point) in setup {
            let vertex = vertex(point, size)?;
            record.stones.push(Placement {
                player,
                vertex,
                setup: true,
            });
        }
        for (player, m) in moves {
            let vertex = match m {
                Move::Pass => "pass".to_string(),
                // FF[3]'s pass, `tt`, on boards up to 19x19.
                Move::Move(Point { x: 19, y: 19 }) if size <= 19 => "pass".to_string(),
                Move::Move(point) => vertex(point, size)?,
            };
            record.stones.push(Placement {
                player,
                vertex,
                setup: false,
            });
        }
    }
    Ok(record)
}

/// The GTP vertex of an SGF point (column from the left, row from the top, from 0).
fn vertex(point: Point, size: usize) -> Result<String, SgfError> {
    let (x, y) = (usize::from(point.x), usize::from(point.y));
    if x >= size || y >= size {
        let letters = [point.x, point.y].map(|c| char::from(b'a' + c.min(25)));
        return Err(SgfError::OffBoard(letters.iter().collect(), size));
    }
    Ok(format!("{}{}", char::from(GTP_COLUMNS[x]), size - y))
}
