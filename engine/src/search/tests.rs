//! Unit tests of the search on the toy game (Nim: lost for the mover iff the pile is 0 mod 4).

use std::collections::HashSet;
use std::time::Duration;

use super::toy::{HashEvaluator, Nim, NimConfig};
use super::*;
use crate::evaluators::{RolloutEvaluator, UniformEvaluator};

fn nim(pile: u32) -> Nim {
    Nim::new(NimConfig { pile })
}

fn search(pile: u32, config: SearchConfig) -> Search<Nim> {
    Search::new(nim(pile), config).expect("valid search")
}

#[test]
fn visit_counts_sum_to_the_simulations() {
    for config in [
        SearchConfig::uct(300),
        SearchConfig::puct(300),
        SearchConfig::gumbel(300),
    ] {
        let mut s = search(21, config);
        let r = match config.algorithm {
            Algorithm::Uct { .. } => s.run(&mut RolloutEvaluator::new(1, 7)),
            _ => s.run(&mut HashEvaluator::default()),
        }
        .unwrap();
        assert_eq!(r.visits.iter().sum::<u32>(), 300, "{:?}", config.algorithm);
        assert_eq!(r.simulations, 300);
        assert!((r.policy.iter().sum::<f32>() - 1.0).abs() < 1e-5);
    }
}

#[test]
fn virtual_loss_gathers_distinct_leaves() {
    let mut config = SearchConfig::puct(200);
    config.leaves_per_batch = 8;
    let mut s = search(40, config);
    let mut leaves = Leaves::new();
    let mut eval = UniformEvaluator::new();
    assert_eq!(s.gather(8, &mut leaves).unwrap(), 1, "the root comes first");
    let (mut priors, mut values) = (vec![0.0; 3], vec![0.0]);
    eval.evaluate(leaves.as_slice(), &mut priors, &mut values);
    s.feed(&priors, &values).unwrap();
    // The root's three children are the only leaves at first; then the frontier is wide enough.
    for expected in [3, 8, 8, 8, 8] {
        leaves.clear();
        assert_eq!(s.gather(8, &mut leaves).unwrap(), expected);
        let nodes: HashSet<u32> = s.pending.iter().map(|p| p.node).collect();
        assert_eq!(nodes.len(), expected, "different leaves");
        let (mut priors, mut values) = (vec![0.0; 3 * expected], vec![0.0; expected]);
        eval.evaluate(leaves.as_slice(), &mut priors, &mut values);
        s.feed(&priors, &values).unwrap();
    }
    assert_eq!(s.simulations(), 35);
    assert!(s.tree.children(0).iter().all(|c| c.in_flight == 0));
}

#[test]
fn tree_reuse_keeps_the_subtree_visits() {
    let mut s = search(21, SearchConfig::puct(400));
    let mut eval = HashEvaluator::default();
    s.run(&mut eval).unwrap();
    let child = s.tree.child_with_action(0, 0).unwrap();
    let kept = *s.tree.node(child);
    let grandchildren: Vec<u32> = s.tree.children(child).iter().map(|c| c.visits).collect();
    let before = s.tree_size();
    s.advance(0).unwrap();
    assert_eq!(s.root().pile(), 20);
    assert_eq!(s.tree.root().visits, kept.visits);
    let after: Vec<u32> = s.tree.children(0).iter().map(|c| c.visits).collect();
    assert_eq!(after, grandchildren);
    assert!(s.tree_size() < before, "the rest of the tree is collected");
    let r = s.run(&mut eval).unwrap();
    assert_eq!(r.simulations, 400);
    assert_eq!(r.visits.iter().sum::<u32>(), kept.visits - 1 + 400);
}

#[test]
fn pooled_stepping_matches_stepping_one_by_one() {
    let configs: Vec<SearchConfig> = (0..4)
        .map(|i| {
            let mut c = if i % 2 == 0 {
                SearchConfig::puct(150)
            } else {
                SearchConfig::gumbel(150)
            };
            c.leaves_per_batch = 1 + i;
            c.root_noise = true;
            c.seed = i as u64;
            c
        })
        .collect();
    let piles = [21, 22, 23, 26];
    let alone: Vec<SearchResult> = (0..4)
        .map(|i| {
            let mut s = search(piles[i], configs[i]);
            s.run(&mut HashEvaluator::default()).unwrap()
        })
        .collect();
    let mut searches: Vec<Search<Nim>> = (0..4).map(|i| search(piles[i], configs[i])).collect();
    let mut eval = HashEvaluator::default();
    SearchPool::new().run(&mut searches, &mut eval).unwrap();
    let pooled: Vec<SearchResult> = searches.iter_mut().map(|s| s.result().unwrap()).collect();
    assert_eq!(pooled, alone);
    assert!(eval.calls < eval.positions / 2, "leaves are batched");
}

#[test]
fn solver_proves_nim_positions() {
    for pile in 1..=13 {
        let mut config = SearchConfig::uct(20_000);
        config.solver = true;
        let r = search(pile, config)
            .run(&mut RolloutEvaluator::new(1, 3))
            .unwrap();
        if pile % 4 == 0 {
            assert_eq!(r.proven, Some(Proof::Loss), "pile {pile}");
            assert_eq!(r.value, -1.0);
        } else {
            assert_eq!(r.proven, Some(Proof::Win), "pile {pile}");
            assert_eq!(
                (pile - 1 - r.action as u32) % 4,
                0,
                "winning move from {pile}"
            );
        }
        assert!(r.simulations < 20_000, "a proven root stops the search");
    }
}

#[test]
fn the_same_seed_gives_the_same_result() {
    let mut config = SearchConfig::puct(300);
    config.root_noise = true;
    config.temperature = 1.0;
    config.seed = 11;
    let run = |config| {
        search(25, config)
            .run(&mut HashEvaluator::default())
            .unwrap()
    };
    assert_eq!(run(config), run(config));
    let g = SearchConfig {
        root_noise: true,
        seed: 5,
        ..SearchConfig::gumbel(64)
    };
    assert_eq!(run(g), run(g));
}

#[test]
fn bad_requests_are_errors() {
    let zero = SearchConfig::puct(0);
    assert_eq!(
        Search::new(nim(5), zero).unwrap_err(),
        SearchError::ZeroBudget
    );
    let mut timed = SearchConfig::puct(10);
    timed.budget.time = Some(Duration::ZERO);
    assert_eq!(timed.validate(), Err(SearchError::ZeroBudget));
    let over = Search::new(nim(0), SearchConfig::puct(10));
    assert_eq!(over.unwrap_err(), SearchError::GameOver);
    let mut s = search(2, SearchConfig::puct(10));
    assert_eq!(s.result().unwrap_err(), SearchError::NotSearched);
    assert_eq!(s.advance(2), Err(SearchError::IllegalAction(2)));
    let mut leaves = Leaves::new();
    s.gather(4, &mut leaves).unwrap();
    assert_eq!(s.gather(4, &mut leaves), Err(SearchError::FeedPending));
    assert!(matches!(
        s.feed(&[0.5], &[0.0]),
        Err(SearchError::BatchMismatch { .. })
    ));
    s.advance(1).unwrap();
    assert_eq!(
        s.run(&mut UniformEvaluator::new()),
        Err(SearchError::GameOver)
    );
    assert_eq!(s.advance(0), Err(SearchError::GameOver));
}

#[test]
fn a_time_budget_stops_the_search() {
    let mut config = SearchConfig::uct(u32::MAX);
    config.budget.time = Some(Duration::from_millis(30));
    let mut s = search(10_000, config);
    let start = Instant::now();
    let r = s.run(&mut RolloutEvaluator::new(1, 1)).unwrap();
    assert!(start.elapsed() < Duration::from_secs(2));
    assert!(r.simulations > 0);
}

#[test]
fn sequential_halving_plan() {
    let plan: Vec<u32> = (0..16).map(|k| gumbel::halving_target(4, 16, k)).collect();
    assert_eq!(plan, [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]);
    assert_eq!(gumbel::halving_target(1, 10, 7), 7);
    // 16 candidates, 16 simulations: each candidate once, then nothing left to halve.
    assert!((0..16).all(|k| gumbel::halving_target(16, 16, k) == 0));
}

#[test]
fn gumbel_spends_the_budget_on_the_survivors() {
    let config = SearchConfig {
        algorithm: Algorithm::Gumbel {
            considered: 2,
            c_visit: 50.0,
            c_scale: 1.0,
        },
        ..SearchConfig::gumbel(40)
    };
    let r = search(21, config)
        .run(&mut HashEvaluator::default())
        .unwrap();
    let visited = r.visits.iter().filter(|&&v| v > 0).count();
    assert_eq!(
        visited, 2,
        "only the two candidates are searched: {:?}",
        r.visits
    );
    assert_eq!(r.visits.iter().max(), Some(&20));
    let improved = r
        .improved_policy
        .expect("Gumbel reports its improved policy");
    assert!((improved.iter().sum::<f32>() - 1.0).abs() < 1e-5);
}
