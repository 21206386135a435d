//! Tests of the Burn network: shapes and masking, batching and caching, batch-norm folding,
//! checkpoints, the fast path on every shipped model, and learning tic-tac-toe from exact labels.
//!
//! Run with `cargo test --release -p rzero --test network`.

mod checkpoint;
mod common;
mod learning;
mod shapes;
mod shipped;
