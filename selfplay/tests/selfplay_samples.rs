//! Self-play samples are consistent with the rules: the policy target is a distribution over
//! the legal moves of the recorded position, and `z` is the real game result for the side to
//! move (flipping sign from one side to the other).

use rzero_engine::evaluators::UniformEvaluator;
use rzero_engine::network::{EvalOptions, NetConfig, NetEvaluator, NetSize, Trainer};
use rzero_engine::{Evaluator, Game, Player};
use rzero_games::connect4::Connect4;
use rzero_games::go::{Go, GoConfig};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::config::{SearchKind, SearchSection};
use rzero_selfplay::play_games::{PlaySettings, SelfPlayGame, play_games};
use rzero_selfplay::{Config, GameKind};

fn search_section(kind: SearchKind, full_fraction: f64) -> SearchSection {
    let preset = Config::preset(GameKind::TicTacToe, None).unwrap();
    SearchSection {
        kind,
        simulations: 24,
        cheap_simulations: 6,
        full_search_fraction: full_fraction,
        leaves_per_batch: 3,
        ..preset.search
    }
}

fn play<G: Game, E: Evaluator<G> + Send>(
    game: &G,
    section: &SearchSection,
    evaluators: Vec<E>,
    games: u64,
) -> Vec<SelfPlayGame> {
    let settings = PlaySettings::new(section);
    let played = play_games(
        game,
        &settings,
        100..100 + games,
        6,
        evaluators,
        42,
        &|_| {},
    );
    let played = played.unwrap();
    assert_eq!(played.games.len() as u64, games);
    assert!(played.stats.calls > 0);
    played.games
}

/// Checks every sample of `records` against the game's rules.
fn check<G: Game>(game: &G, records: &[SelfPlayGame], all_recorded: bool) {
    let mut recorded = 0;
    let mut plies = 0;
    for record in records {
        let result = |mover: Player| record.status.value_for(mover).expect("game ended");
        assert!((100..100 + records.len() as u64).contains(&record.id));
        assert!(record.samples.len() as u64 <= record.plies);
        for s in &record.samples {
            assert_eq!(s.game_id, record.id);
            let mask = s.mask();
            let sum: f32 = s.policy.iter().sum();
            assert!((sum - 1.0).abs() < 1e-4, "policy sums to {sum}");
            for (p, legal) in s.policy.iter().zip(&mask) {
                assert!(
                    *p >= 0.0 && (legal | (*p == 0.0)),
                    "weight on an illegal move"
                );
            }
            // Both games alternate turns from the first player.
            let mover = if s.ply % 2 == 0 {
                Player::First
            } else {
                Player::Second
            };
            assert!([-1.0, 0.0, 1.0].contains(&s.z));
            assert_eq!(s.z, result(mover), "z of ply {}", s.ply);
            assert!((-1.0..=1.0).contains(&s.root_value));
            assert_eq!(s.planes_len(), game.shape().len());
            if G::NAME != "go" {
                assert!(s.ownership.is_empty() && s.score.is_none(), "no territory");
            }
        }
        let pl: Vec<u32> = record.samples.iter().map(|s| s.ply).collect();
        assert!(pl.windows(2).all(|w| w[0] < w[1]), "plies in order");
        recorded += record.samples.len() as u64;
        plies += record.plies;
    }
    if all_recorded {
        assert_eq!(recorded, plies);
    } else {
        assert!(recorded < plies, "cheap searches are not recorded");
    }
}

#[test]
fn go_samples_carry_the_final_owner_of_every_point_and_the_margin_for_the_mover() {
    let game = Go::new(GoConfig {
        size: 5,
        komi: 7.5,
        ..GoConfig::default()
    });
    let section = search_section(SearchKind::Puct, 1.0);
    let records = play(&game, &section, vec![UniformEvaluator::new(); 2], 4);
    check(&game, &records, true);
    for record in &records {
        for s in &record.samples {
            assert_eq!(s.ownership.len(), 25);
            assert!(s.ownership.iter().all(|o| (-1..=1).contains(o)));
            // The mover's area minus the opponent's, with komi given (Black) or received.
            let komi = if s.ply % 2 == 0 { -7.5 } else { 7.5 };
            let area: i32 = s.ownership.iter().map(|&o| i32::from(o)).sum();
            let score = s.score.expect("Go is scored");
            assert_eq!(score, area as f32 + komi, "ply {}", s.ply);
            assert_eq!(s.z, score.signum(), "the count decides the game");
        }
        let first = &record.samples[0];
        let second = &record.samples[1];
        assert_eq!(first.score.unwrap(), -second.score.unwrap());
        let negated: Vec<i8> = second.ownership.iter().map(|&o| -o).collect();
        assert_eq!(first.ownership, negated, "one board, two points of view");
    }
}

#[test]
fn puct_samples_follow_the_rules_with_playout_cap_randomization() {
    let game = TicTacToe::default();
    let section = search_section(SearchKind::Puct, 0.5);
    let evaluators = vec![UniformEvaluator::new(), UniformEvaluator::new()];
    let records = play(&game, &section, evaluators, 24);
    check(&game, &records, false);
    let again = play(&game, &section, vec![UniformEvaluator::new(); 2], 24);
    assert_eq!(records, again, "self-play is reproducible");
}

#[test]
fn gumbel_samples_with_a_network_follow_the_rules() {
    let game = Connect4::default();
    let net = NetConfig::for_game(&game, NetSize::new(1, 8));
    let trainer = Trainer::new(net, Default::default(), 1).unwrap();
    let evaluator = NetEvaluator::new(trainer.network(), &game, EvalOptions::default()).unwrap();
    let section = search_section(SearchKind::Gumbel, 1.0);
    let records = play(&game, &section, vec![evaluator], 6);
    check(&game, &records, true);
    // Every game records its result on both sides: the loser's positions have -1.
    for r in records
        .iter()
        .filter(|r| !r.status.eq(&rzero_engine::Status::Draw))
    {
        let zs: Vec<f32> = r.samples.iter().map(|s| s.z).collect();
        assert!(zs.windows(2).all(|w| w[0] == -w[1]), "{zs:?}");
    }
}

#[test]
fn random_openings_are_played_but_not_recorded() {
    let game = Connect4::default();
    let section = SearchSection {
        random_opening_plies: 3,
        ..search_section(SearchKind::Puct, 1.0)
    };
    let records = play(&game, &section, vec![UniformEvaluator::new()], 24);
    check(&game, &records, false);
    let mut starts = Vec::new();
    for r in &records {
        // Every searched move is recorded (full fraction 1), so the samples are the game
        // after its opening, ply by ply.
        let start = r.samples[0].ply;
        assert_eq!(u64::from(start) + r.samples.len() as u64, r.plies);
        starts.push(start);
    }
    assert!(starts.iter().all(|&s| s <= 3), "{starts:?}");
    assert!(
        starts.contains(&0) && starts.iter().any(|&s| s > 0),
        "{starts:?}"
    );
}

#[test]
fn the_solver_proves_the_winning_move_of_every_decisive_game() {
    let game = Connect4::default();
    let last_root_values = |solver: bool| -> Vec<f32> {
        let section = SearchSection {
            solver,
            ..search_section(SearchKind::Gumbel, 1.0)
        };
        let records = play(&game, &section, vec![UniformEvaluator::new()], 24);
        check(&game, &records, true);
        let decisive = records
            .iter()
            .filter(|r| r.status != rzero_engine::Status::Draw);
        decisive
            .map(|r| r.samples.last().expect("every move recorded").root_value)
            .collect()
    };
    // With the solver, the search before the game's last (winning) move proves the win.
    let proven = last_root_values(true);
    assert!(proven.len() > 12, "{} decisive games", proven.len());
    assert!(proven.iter().all(|&v| v == 1.0), "{proven:?}");
    // Without it, that root's value is a mean over the moves the search tried.
    assert!(last_root_values(false).iter().any(|&v| v < 1.0));
}

/// A connect-four sample's stones as (side to move, other side) bit sets over the 42 cells.
fn stones(s: &rzero_selfplay::replay::Sample) -> (u64, u64) {
    let planes = s.planes();
    let bits = |plane: &[f32]| {
        plane
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .fold(0u64, |acc, (i, _)| acc | 1 << i)
    };
    (bits(&planes[..42]), bits(&planes[42..]))
}

#[test]
fn forks_start_from_an_earlier_game_with_another_move() {
    let game = Connect4::default();
    let section = SearchSection {
        fork_fraction: 0.5,
        ..search_section(SearchKind::Puct, 1.0)
    };
    let records = play(&game, &section, vec![UniformEvaluator::new()], 40);
    check(&game, &records, false);
    let again = play(&game, &section, vec![UniformEvaluator::new()], 40);
    assert_eq!(records, again, "forks are reproducible");
    // Without random openings every fresh game starts at ply 0; a fork starts one move after a
    // position of an earlier game (all moves are recorded), with a move that game did not play.
    let forked: Vec<&SelfPlayGame> = records.iter().filter(|r| r.samples[0].ply > 0).collect();
    assert!(forked.len() >= 8, "{} forks of 40 games", forked.len());
    for fork in forked {
        let first = &fork.samples[0];
        assert_eq!(u64::from(first.ply) + fork.samples.len() as u64, fork.plies);
        let child = stones(first);
        let (mine, theirs) = child;
        let is_parent = |s: &rzero_selfplay::replay::Sample| {
            let (p_mine, p_theirs) = stones(s);
            s.ply + 1 == first.ply
                && mine == p_theirs
                && theirs & p_mine == p_mine
                && (theirs & !p_mine).count_ones() == 1
        };
        // Some position one move before the fork, where its game played another move (or
        // ended the game).
        let found = records.iter().any(|r| {
            r.samples.iter().enumerate().any(|(i, s)| {
                is_parent(s)
                    && r.samples
                        .get(i + 1)
                        .is_none_or(|next| stones(next) != child)
            })
        });
        assert!(found, "no parent for game {}", fork.id);
    }
    let fresh = play(
        &game,
        &search_section(SearchKind::Puct, 1.0),
        vec![UniformEvaluator::new()],
        40,
    );
    assert!(
        fresh.iter().all(|r| r.samples[0].ply == 0),
        "no forks when off"
    );
}
