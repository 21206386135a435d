//! The Go Text Protocol (GTP v2), both ways:
//! - [`protocol`]: command lines, responses and colours; [`input`]: the server's input, read on a
//!   thread;
//! - [`client`]: an external engine run as a child process, as a match player (`gtp:` specs);
//! - [`server`]: `play --gtp`, any player behind the protocol, for any of the games (their own
//!   move notation; `b` is the first player, `w` the second); [`analyze`]: the analysis
//!   commands GUIs use (`lz-analyze`, `kata-analyze`...); [`handicap`]: Go's fixed handicap
//!   layout.

pub mod analyze;
pub mod client;
pub mod handicap;
pub mod input;
pub mod protocol;
pub mod server;
