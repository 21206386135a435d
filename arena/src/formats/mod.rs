//! What matches write and print: results files, SGF and the ratings table.
//!
//! - [`records`]: one JSON line per finished game, crash-safe appends, merging and resuming;
//! - [`sgf`]: Go games written as SGF FF\[4\]; [`sgf_read`]: Go records read from SGF;
//! - [`table`]: the plain-text ratings table; [`ratings`]: records to table, one way for all.

pub mod ratings;
pub mod records;
pub mod sgf;
pub mod sgf_read;
pub mod table;
