//! Classic UCT on connect-four: each leaf valued by a random game played on from it, no network.
//! One search plays both sides, keeping its tree below each move played; prints the moves with
//! the searcher's value and the result.
//!
//! `cargo run --release -p rzero-engine --example uct_connect4 [-- SIMULATIONS]` (default 2000).

use std::error::Error;

use rzero_engine::Game;
use rzero_engine::evaluators::RolloutEvaluator;
use rzero_engine::search::{Search, SearchConfig};
use rzero_games::connect4::Connect4;

fn main() -> Result<(), Box<dyn Error>> {
    let simulations = match std::env::args().nth(1) {
        Some(n) => n.parse()?,
        None => 2000,
    };
    let config = SearchConfig {
        seed: 7,
        ..SearchConfig::uct(simulations)
    };
    // One random rollout per leaf, seeded: the same game on every run.
    let mut rollouts = RolloutEvaluator::new(1, 7);
    // The search keeps the game: `advance` plays a move and keeps the tree below it.
    let mut search = Search::new(Connect4::default(), config)?;
    while !search.root().status().is_over() {
        let result = search.run(&mut rollouts)?;
        let game = search.root();
        println!(
            "{:?} plays {} (value {:+.2} after {} simulations)",
            game.to_move(),
            game.action_name(result.action),
            result.value,
            result.simulations
        );
        search.advance(result.action)?;
    }
    let end = search.root();
    println!("{end}\nresult: {:?}", end.status());
    Ok(())
}
