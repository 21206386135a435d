//! The search on real games: tactics with the rules as the only guide, the MCTS-solver against
//! the exact tic-tac-toe values, Gumbel against misleading priors, reproducibility and errors.
//!
//! `cargo test --release -p rzero --test integration search::`

use rzero_engine::evaluators::{RolloutEvaluator, UniformEvaluator};
use rzero_engine::minimax::Minimax;
use rzero_engine::search::{Proof, Search, SearchConfig, SearchError, SearchPool, SearchResult};
use rzero_engine::{Action, Evaluator, Game, Status};
use rzero_games::connect4::Connect4;
use rzero_games::connect4::pons::PonsSet;
use rzero_games::tictactoe::TicTacToe;

/// Positions of one of Pascal Pons' connect-four benchmark sets (data/connect4).
fn pons_positions(set: &str) -> Vec<Connect4> {
    let set = PonsSet::named(set).expect("a Pons set");
    let positions = set.positions().expect("the compiled-in set parses");
    positions.into_iter().map(|p| p.game).collect()
}

/// The moves of `game` that win on the spot, by the rules.
fn winning_moves<G: Game>(game: &G) -> Vec<Action> {
    let mut legal = Vec::new();
    game.legal_actions(&mut legal);
    legal
        .into_iter()
        .filter(|&a| {
            let mut g = game.clone();
            g.play(a);
            g.status() == Status::Won(game.to_move())
        })
        .collect()
}

/// The block of `game`, if the side to move cannot win at once and the opponent threatens to
/// win at exactly one place: the move after which the opponent has no winning reply, such that
/// after any other move the opponent wins right there.
fn only_block<G: Game>(game: &G) -> Option<Action> {
    if !winning_moves(game).is_empty() {
        return None;
    }
    let mut legal = Vec::new();
    game.legal_actions(&mut legal);
    let after = |a: Action| {
        let mut g = game.clone();
        g.play(a);
        winning_moves(&g)
    };
    let safe: Vec<Action> = legal
        .iter()
        .copied()
        .filter(|&a| after(a).is_empty())
        .collect();
    match safe[..] {
        [block] if legal.len() > 1 => legal
            .iter()
            .all(|&b| b == block || after(b).contains(&block))
            .then_some(block),
        _ => None,
    }
}

fn puct_result<G: Game>(game: &G, simulations: u32) -> SearchResult {
    Search::new(game.clone(), SearchConfig::puct(simulations))
        .unwrap()
        .run(&mut UniformEvaluator::new())
        .unwrap()
}

/// Pons' sets hold no position with a win in one, but many with a threat to block; a wrong
/// move there hands the opponent a win in one.
#[test]
fn puct_finds_connect_four_wins_in_one_and_blocks_losses_in_one() {
    let blocks: Vec<(Connect4, Action)> = ["Test_L3_R1", "Test_L2_R1"]
        .iter()
        .flat_map(|set| pons_positions(set))
        .filter_map(|g| only_block(&g).map(|a| (g, a)))
        .step_by(5)
        .take(80)
        .collect();
    assert_eq!(blocks.len(), 80, "enough test positions");
    let mut legal = Vec::new();
    for (game, block) in blocks {
        let r = puct_result(&game, 1_000);
        assert_eq!(r.action, block, "missed the block in\n{game}");
        game.legal_actions(&mut legal);
        let mut blunder = game;
        blunder.play(*legal.iter().find(|&&a| a != block).unwrap());
        let r = puct_result(&blunder, 1_000);
        assert!(
            winning_moves(&blunder).contains(&r.action),
            "missed a win in\n{blunder}"
        );
        assert!(r.value > 0.9, "a win in one is worth almost 1: {}", r.value);
    }
}

#[test]
fn puct_finds_tictactoe_wins_and_blocks() {
    // X: a1 b1, O: a2 b2, X to move: c1 wins (and c2 would not do).
    let win = TicTacToe::from_moves("a1 a2 b1 b2").unwrap();
    assert_eq!(puct_result(&win, 300).action, 2);
    // X: b2 c1, O: a1 a3, X to move: only a2 stops a-column.
    let block = TicTacToe::from_moves("b2 a1 c1 a3").unwrap();
    assert_eq!(only_block(&block), Some(3));
    assert_eq!(puct_result(&block, 300).action, 3);
}

fn solver_config(simulations: u32) -> SearchConfig {
    SearchConfig {
        solver: true,
        ..SearchConfig::uct(simulations)
    }
}

#[test]
fn the_solver_proves_the_tictactoe_root_a_draw() {
    let mut search = Search::new(TicTacToe::default(), solver_config(100_000)).unwrap();
    let r = search.run(&mut RolloutEvaluator::new(1, 9)).unwrap();
    assert_eq!(
        r.proven,
        Some(Proof::Draw),
        "after {} simulations",
        r.simulations
    );
    assert_eq!(r.value, 0.0);
    assert!(r.simulations < 100_000, "a proven root ends the search");
}

/// Every tic-tac-toe position reachable in play, in a fixed order.
fn all_positions() -> Vec<TicTacToe> {
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    let mut stack = vec![TicTacToe::default()];
    let mut legal = Vec::new();
    while let Some(g) = stack.pop() {
        if !seen.insert(g.hash()) {
            continue;
        }
        out.push(g);
        g.legal_actions(&mut legal);
        stack.extend(legal.iter().map(|&a| {
            let mut c = g;
            c.play(a);
            c
        }));
    }
    out
}

#[test]
fn the_solver_proves_won_lost_and_drawn_positions_exactly() {
    let mut minimax = Minimax::new();
    let positions: Vec<TicTacToe> = all_positions()
        .into_iter()
        .filter(|g| !g.status().is_over() && g.ply() >= 2)
        .step_by(7)
        .collect();
    let mut proofs = [0; 3];
    for game in &positions {
        let exact = minimax.value(game).unwrap();
        let r = Search::new(*game, solver_config(100_000))
            .unwrap()
            .run(&mut RolloutEvaluator::new(1, game.hash()))
            .unwrap();
        let proof = r.proven.unwrap_or_else(|| panic!("not proven:\n{game}"));
        assert_eq!(proof.value(), exact, "wrong proof for\n{game}");
        proofs[(exact + 1.0) as usize] += 1;
        if proof == Proof::Win {
            assert!(minimax.best_actions(game).unwrap().contains(&r.action));
        }
    }
    assert!(
        proofs.iter().all(|&n| n > 10),
        "losses, draws and wins: {proofs:?}"
    );
}

/// An evaluator with misleading priors: 90% on the highest legal action, the rest uniform; its
/// values are honest (the mean of 64 random rollouts).
struct Misleading(RolloutEvaluator<TicTacToe>);

impl Evaluator<TicTacToe> for Misleading {
    fn evaluate(&mut self, positions: &[TicTacToe], priors: &mut [f32], values: &mut [f32]) {
        self.0.evaluate(positions, priors, values);
        for p in priors.chunks_mut(9) {
            let legal: Vec<usize> = (0..9).filter(|&a| p[a] > 0.0).collect();
            let rest = 0.1 / (legal.len() - 1).max(1) as f32;
            for &a in &legal {
                p[a] = rest;
            }
            p[*legal.last().unwrap()] = if legal.len() > 1 { 0.9 } else { 1.0 };
        }
    }
}

/// X (b2, c1) must block O's a-column at a2; the misleading priors put 90% on c3, which loses
/// at once. Gumbel gives every legal move a visit before halving and ranks them by completed
/// Q with a large sigma scale, so 16 simulations are enough to overrule the prior, while PUCT
/// with 16 simulations follows it.
#[test]
fn gumbel_overrules_misleading_priors_with_sixteen_simulations() {
    let game = TicTacToe::from_moves("b2 a1 c1 a3").unwrap();
    assert_eq!(Minimax::new().best_actions(&game).unwrap(), vec![3]);
    let reference = Search::new(game, SearchConfig::uct(10_000))
        .unwrap()
        .run(&mut RolloutEvaluator::new(1, 5))
        .unwrap();
    assert_eq!(reference.action, 3, "10,000-simulation UCT blocks at a2");
    let mut misleading = Misleading(RolloutEvaluator::new(64, 6));
    for seed in 0..10 {
        let config = SearchConfig {
            root_noise: true,
            seed,
            ..SearchConfig::gumbel(16)
        };
        let r = Search::new(game, config)
            .unwrap()
            .run(&mut misleading)
            .unwrap();
        assert_eq!(r.action, reference.action, "Gumbel with seed {seed}");
        let improved = r.improved_policy.unwrap();
        assert!(
            improved[3] > 0.5,
            "the improved policy moves to a2: {improved:?}"
        );
    }
    let puct = Search::new(game, SearchConfig::puct(16))
        .unwrap()
        .run(&mut misleading)
        .unwrap();
    assert_eq!(puct.action, 8, "PUCT with 16 simulations trusts the prior");
}

#[test]
fn the_same_seed_gives_the_same_result() {
    let game = Connect4::from_moves("4453").unwrap();
    for config in [
        SearchConfig::uct(2_000),
        SearchConfig::puct(500),
        SearchConfig::gumbel(200),
    ] {
        let config = SearchConfig {
            root_noise: true,
            temperature: 1.0,
            seed: 42,
            leaves_per_batch: 4,
            ..config
        };
        let run = || {
            Search::new(game, config)
                .unwrap()
                .run(&mut RolloutEvaluator::new(1, 7))
                .unwrap()
        };
        assert_eq!(run(), run(), "{:?}", config.algorithm);
    }
}

#[test]
fn pooled_connect_four_searches_match_single_ones() {
    let games: Vec<Connect4> = pons_positions("Test_L2_R2").into_iter().take(6).collect();
    let config = |i: usize| SearchConfig {
        leaves_per_batch: 8,
        root_noise: true,
        seed: i as u64,
        ..SearchConfig::puct(300)
    };
    let single: Vec<SearchResult> = games
        .iter()
        .enumerate()
        .map(|(i, g)| {
            let mut s = Search::new(*g, config(i)).unwrap();
            s.run(&mut UniformEvaluator::new()).unwrap()
        })
        .collect();
    let mut searches: Vec<Search<Connect4>> = games
        .iter()
        .enumerate()
        .map(|(i, g)| Search::new(*g, config(i)).unwrap())
        .collect();
    SearchPool::new()
        .run(&mut searches, &mut UniformEvaluator::new())
        .unwrap();
    let pooled: Vec<SearchResult> = searches.iter_mut().map(|s| s.result().unwrap()).collect();
    assert_eq!(pooled, single);
}

#[test]
fn bad_requests_are_errors_not_panics() {
    let zero = Search::new(TicTacToe::default(), SearchConfig::uct(0));
    assert_eq!(zero.unwrap_err(), SearchError::ZeroBudget);
    let over = TicTacToe::from_moves("a1 a2 b1 b2 c1").unwrap();
    let finished = Search::new(over, SearchConfig::uct(10));
    assert_eq!(finished.unwrap_err(), SearchError::GameOver);
    let mut search = Search::new(
        TicTacToe::from_moves("a1 a2 b1 b2").unwrap(),
        SearchConfig::uct(50),
    )
    .unwrap();
    assert_eq!(search.advance(0), Err(SearchError::IllegalAction(0)));
    search.advance(2).unwrap();
    assert_eq!(
        search.run(&mut UniformEvaluator::new()),
        Err(SearchError::GameOver)
    );
    assert_eq!(search.advance(5), Err(SearchError::GameOver));
    assert_eq!(search.set_root(over), Err(SearchError::GameOver));
    assert!(!SearchError::ZeroBudget.to_string().contains('\n'));
}
