//! The Go Text Protocol (GTP v2), both ways:
//! - [`protocol`]: command lines, responses and colours; [`input`]: the server's input, read on a
//!   thread;
//! - [`client`]: an external engine run as a child process, as a match player (`gtp:` specs);
//! - [`server`]: `play --gtp`, any player behind the protocol, for any of the games (their own
//!   move notation; `b` is the first player, `w` the second), from one table of commands whose
//!   handlers live by concern: `moves` (`play`, `genmove`, `undo`), `clock` (the time
//!   commands), `setup` (board size, komi, handicap, SGF), `scoring` (`final_score`, dead
//!   stones) and `search` (analysis streams, pondering); [`error`]: the failure responses;
//!   [`analyze`]: the analysis commands GUIs use (`lz-analyze`, `kata-analyze`...), their
//!   arguments and lines; [`handicap`]: Go's fixed handicap layout.

pub mod analyze;
pub mod client;
mod clock;
pub mod error;
pub mod handicap;
pub mod input;
mod moves;
pub mod protocol;
mod scoring;
mod search;
pub mod server;
mod setup;
