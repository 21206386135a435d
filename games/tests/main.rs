//! Integration tests of the games against ground truth in `data/`: position counts, Pons'
//! solver sets, GNU Go's records, and the rules' symmetries and notation.
//!
//! One binary for all of them (a binary per file compiled the same generic code once per file).
//! Run one file's tests with e.g. `cargo test --release -p rzero-games --test
//! integration connect4_counts::`.

mod connect4_support;
mod go_support;

mod connect4_counts;
mod connect4_pons;
mod connect4_rules;
mod connect4_solver;
mod connect4_symmetry;
mod go_counts;
mod go_eyes;
mod go_final_status;
mod go_gnugo;
mod go_inputs;
mod go_notation;
mod go_oracle;
mod go_rules;
mod go_symmetry;
mod notation_fuzz;
mod oracles;
mod tictactoe;
