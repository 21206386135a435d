//! Go games as SGF FF\[4\] text, from GTP vertices, so it needs no Go implementation.
//!
//! SGF points are two letters, column then row, both counted from the top-left corner from `a`;
//! GTP columns skip `I` and GTP row 1 is the bottom, so SGF row = size - rank. A pass is the empty
//! value `[]` (FF\[4\]). Black moves first; handicap stones are not written.

/// GTP column letters (no `I`), enough for the largest GTP board, 25 x 25.
pub(crate) const GTP_COLUMNS: &[u8] = b"ABCDEFGHJKLMNOPQRSTUVWXYZ";

/// A finished Go game, as the SGF header and move list need it.
#[derive(Clone, Debug, PartialEq)]
pub struct GoGame<'a> {
    /// Board size (1 to 25).
    pub size: usize,
    /// Komi.
    pub komi: f64,
    /// Rules name for `RU` (e.g. `Chinese`, or the ko rule used).
    pub rules: &'a str,
    /// Black player name.
    pub black: &'a str,
    /// White player name.
    pub white: &'a str,
    /// Result in SGF form: `B+3.5`, `W+R`, `0` (draw), `Void`...
    pub result: &'a str,
    /// Moves as GTP vertices (`D4`, `pass`), Black's first.
    pub moves: &'a [String],
}

/// Why a game could not be written or read.
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum SgfError {
    /// Board size outside 1 to 25.
    #[error("board size {0} is outside 1 to 25")]
    BadSize(usize),
    /// Komi is not a finite number.
    #[error("komi {0} is not a finite number")]
    BadKomi(f64),
    /// A move is not a vertex of the board nor `pass`.
    #[error("move {index} ({vertex:?}) is not a vertex of a {size}x{size} board or pass")]
    BadVertex {
        /// 0-based move number.
        index: usize,
        /// The move as given.
        vertex: String,
        /// Board size.
        size: usize,
    },
    /// The text is not SGF (or not a Go game).
    #[error("not an SGF Go record: {0}")]
    Parse(String),
    /// The collection holds no game.
    #[error("the file holds no game")]
    NoGame,
    /// A board of two sizes.
    #[error("the board {0}x{1} is not square")]
    NotSquare(u8, u8),
    /// A point beyond the board.
    #[error("point {0} is off the {1}x{1} board")]
    OffBoard(String, usize),
    /// A stone or size property whose value does not parse.
    #[error("malformed property {0}")]
    BadProperty(String),
    /// Something the reader does not take.
    #[error("{0} is not supported")]
    Unsupported(&'static str),
}

/// Writes `game` as one line of SGF.
pub fn write_go(game: &GoGame) -> Result<String, SgfError> {
    if !(1..=GTP_COLUMNS.len()).contains(&game.size) {
        return Err(SgfError::BadSize(game.size));
    }
    if !game.komi.is_finite() {
        return Err(SgfError::BadKomi(game.komi));
    }
    let mut sgf = format!(
        "(;FF[4]GM[1]SZ[{}]KM[{}]RU[{}]PB[{}]PW[{}]RE[{}]",
        game.size,
        game.komi,
        escape(game.rules),
        escape(game.black),
        escape(game.white),
        escape(game.result)
    );
    for (index, vertex) in game.moves.iter().enumerate() {
        let point = sgf_point(vertex, game.size).ok_or_else(|| SgfError::BadVertex {
            index,
            vertex: vertex.clone(),
            size: game.size,
        })?;
        let colour = if index.is_multiple_of(2) { 'B' } else { 'W' };
        sgf.push_str(&format!(";{colour}[{point}]"));
    }
    sgf.push(')');
    Ok(sgf)
}

/// The SGF point of a GTP vertex on a `size` board (`""` for a pass), `None` if invalid.
pub fn sgf_point(vertex: &str, size: usize) -> Option<String> {
    if vertex.eq_ignore_ascii_case("pass") {
        return Some(String::new());
    }
    let letter = vertex.bytes().next()?.to_ascii_uppercase();
    let column = GTP_COLUMNS.iter().position(|&c| c == letter)?;
    let rank: usize = vertex.get(1..)?.parse().ok()?;
    if column >= size || rank == 0 || rank > size || vertex[1..].starts_with('+') {
        return None;
    }
    Some(
        [sgf_letter(column), sgf_letter(size - rank)]
            .iter()
            .collect(),
    )
}

fn sgf_letter(i: usize) -> char {
    char::from(b'a' + i as u8)
}

/// Escapes a SimpleText value: `\` and `]` get a backslash.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c == '\\' || c == ']' {
            out.push('\\');
        }
        out.push(c);
    }
    out
}
