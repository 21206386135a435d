//! Why the server refuses a command: each variant's message is the text of its GTP failure
//! response (`? message`), so the controller reads what it always has.

use std::io;

use rzero_engine::contest::Failure;

use crate::formats::sgf::SgfError;

/// A GTP failure response.
#[derive(Debug, thiserror::Error)]
pub enum GtpError {
    /// The name is no command this game answers.
    #[error("unknown command")]
    UnknownCommand,
    /// The arguments do not have the command's form.
    #[error("syntax error")]
    Syntax,
    /// A colour that is neither side.
    #[error("invalid color")]
    InvalidColor,
    /// A vertex (or move) the game cannot read.
    #[error("invalid coordinate")]
    InvalidCoordinate,
    /// A move the rules forbid here.
    #[error("illegal move")]
    IllegalMove,
    /// `undo` with no move played.
    #[error("cannot undo")]
    CannotUndo,
    /// A move or analysis asked of a finished game.
    #[error("the game is over")]
    GameOver,
    /// Handicap stones on a board with moves.
    #[error("board not empty")]
    BoardNotEmpty,
    /// A handicap the layout does not have.
    #[error("invalid number of stones")]
    InvalidStones,
    /// A handicap stone that cannot be placed, and why.
    #[error("{why}: {vertex}")]
    Handicap {
        /// Why the stone was refused.
        why: Box<GtpError>,
        /// The stone's vertex.
        vertex: String,
    },
    /// `boardsize` with no whole number.
    #[error("boardsize not an integer")]
    SizeNotInteger,
    /// A board size the game or the player cannot take.
    #[error("unacceptable size")]
    UnacceptableSize,
    /// `komi` with no finite number.
    #[error("komi not a float")]
    KomiNotFloat,
    /// `loadsgf` with no file.
    #[error("missing file name")]
    MissingFile,
    /// `loadsgf` with a move number that is no whole number.
    #[error("move number not an integer")]
    MoveNumberNotInteger,
    /// `loadsgf` of a file that cannot be read.
    #[error("cannot load file")]
    CannotLoad,
    /// `loadsgf` of a file that is no Go record.
    #[error("cannot load file: {0}")]
    BadRecord(SgfError),
    /// A stone of a loaded record that cannot be played, and why.
    #[error("illegal move in file: {colour} {vertex} ({why})")]
    IllegalInFile {
        /// The stone's colour, as GTP names it.
        colour: &'static str,
        /// The stone's vertex.
        vertex: String,
        /// Why the stone was refused.
        why: Box<GtpError>,
    },
    /// The game cannot be written as SGF.
    #[error("{0}")]
    Sgf(#[from] SgfError),
    /// `printsgf FILE` could not write the file.
    #[error("cannot write {file}: {source}")]
    Write {
        /// The file as given.
        file: String,
        /// Why not.
        source: io::Error,
    },
    /// The player failed.
    #[error("engine failed: {0}")]
    Engine(#[from] Failure),
    /// The player chose a move the rules forbid.
    #[error("engine failed: it chose an illegal move")]
    EngineIllegal,
    /// Analysis asked of a player that does not search.
    #[error("the player has no search to analyse")]
    NoSearch,
    /// An analysis option this server does not offer.
    #[error("{0} is not supported")]
    Unsupported(String),
}
