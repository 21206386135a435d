//! Integration tests of the training loop through the `selfplay` binary: configuration, run
//! directories, replay, metrics, resuming, scale-out over real object stores, and the GPU.
//!
//! One binary for all of them (a binary per file compiled the same generic code once per file).
//! Run one file's tests with e.g. `cargo test --release -p rzero-selfplay --test
//! integration checkpoint_fuzz::`.

mod common;
mod fuzz;
mod servers;

mod checkpoint_fuzz;
mod cli;
mod config;
mod deploy;
mod device;
mod metrics;
mod parsers_fuzz;
mod replay;
mod rundir;
mod scaleout;
mod selfplay_resume;
mod selfplay_samples;
mod stores;
mod training_loop;
mod version;
