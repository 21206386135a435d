//! End-to-end tests of the workspace: the bots and the search against exact solvers, opening
//! books, the TD(0) baseline, the Burn network, that the repository needs nothing outside it, and
//! that the docs naming files and commands stay true.
//!
//! One binary for all of them but `search_alloc`, which counts allocations with its own global
//! allocator. Run one file's tests with e.g. `cargo test --release -p rzero --test integration
//! search::`.

mod bots;
mod docs;
mod network;
mod opening;
mod search;
mod self_contained;
mod td;
