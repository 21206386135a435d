//! Tests of the Burn network: shapes and masking, batching and caching, batch-norm folding,
//! checkpoints, the fast path on every shipped model, learning tic-tac-toe from exact labels and
//! the ends of Go games (the ownership and score heads);
//! with the `wgpu` feature, the same network on a GPU against the CPU.
//!
//! Run with `cargo test --release -p rzero --test integration network::` (`--features wgpu` for
//! the GPU).

mod checkpoint;
mod common;
#[cfg(feature = "wgpu")]
mod device;
mod heads;
mod learning;
mod shapes;
mod shipped;
