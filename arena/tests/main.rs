//! Integration tests of the arena: matches, ratings, GTP (against GNU Go where it is
//! installed), terminal play and the shipped models, through the `arena` and `play` binaries.
//!
//! One binary for all of them (a binary per file compiled the same generic code once per file).
//! Run one file's tests with e.g. `cargo test --release -p rzero-arena --test
//! integration arena_cli::`.

mod common;
mod support;

mod arena_cli;
mod device;
mod elo;
mod go_inputs;
mod gtp;
mod gtp_fuzz;
mod gtp_gui;
mod gtp_ponder;
mod gtp_sgf;
mod matches;
mod models;
mod parsers_fuzz;
mod play;
mod records;
mod review;
mod sgf;
mod spec;
mod sprt;
mod table;
mod version;
