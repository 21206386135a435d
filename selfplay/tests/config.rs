//! The configuration: presets, the TOML round trip, partial files, errors and overrides.

use crate::common;

use std::path::Path;

use rzero_selfplay::config::{LrSchedule, SearchKind, resolve};
use rzero_selfplay::{Config, GameKind, Overrides};

fn presets() -> Vec<Config> {
    let mut all = vec![
        Config::preset(GameKind::TicTacToe, None).unwrap(),
        Config::preset(GameKind::Connect4, None).unwrap(),
    ];
    for size in 5..=9 {
        all.push(Config::preset(GameKind::Go, Some(size)).unwrap());
    }
    all
}

fn go_flags() -> Overrides {
    Overrides {
        game: Some(GameKind::Go),
        ..Overrides::default()
    }
}

/// The error message of resolving `text` as a config file with `overrides`.
fn error_of(text: &str, overrides: &Overrides) -> String {
    let dir = common::tempdir();
    let path = common::write_file(dir.path(), "run.toml", text);
    let err = resolve(Some(&path), overrides).unwrap_err().to_string();
    assert!(err.contains("run.toml"), "the file is named: {err}");
    assert!(!err.contains('\n'), "one line: {err}");
    err
}

#[test]
fn every_preset_round_trips_through_toml() {
    for config in presets() {
        let text = config.to_toml();
        let back = Config::from_toml(&text, Path::new("x.toml")).unwrap();
        assert_eq!(back, config);
        assert_eq!(back.hash(), config.hash());
    }
}

#[test]
fn presets_follow_their_documented_rules() {
    let go9 = Config::preset(GameKind::Go, None).unwrap();
    assert_eq!((go9.game.size, go9.game.komi), (9, 7.5));
    assert_eq!(go9.search.dirichlet_alpha, 0.25); // 10 / (81 / 2), rounded
    assert_eq!(go9.search.temperature_plies, 20); // a quarter of the 81 points
    assert!(!go9.evaluation.solver_positions);
    let ttt = Config::preset(GameKind::TicTacToe, None).unwrap();
    assert_eq!(ttt.search.full_search_fraction, 1.0);
    assert!(
        ttt.network.blocks * ttt.network.channels <= 64,
        "small network"
    );
    assert_eq!(
        Config::preset(GameKind::Go, Some(5))
            .unwrap()
            .search
            .dirichlet_alpha,
        0.8
    );
}

#[test]
fn bad_preset_sizes_are_refused() {
    assert!(Config::preset(GameKind::TicTacToe, Some(4)).is_err());
    assert!(Config::preset(GameKind::Connect4, Some(6)).is_err());
    let err = Config::preset(GameKind::Go, Some(20))
        .unwrap_err()
        .to_string();
    assert!(err.contains("game.size"), "{err}");
}

#[test]
fn hash_ignores_budget_and_threads_only() {
    let base = Config::preset(GameKind::Connect4, None).unwrap();
    let mut budget = base.clone();
    budget.run.iterations += 7;
    budget.run.hours = 3.0;
    budget.selfplay.threads = 16;
    assert_eq!(budget.hash(), base.hash());
    let mut learning = base.clone();
    learning.training.learning_rate *= 2.0;
    assert_ne!(learning.hash(), base.hash());
    let mut seeded = base.clone();
    seeded.run.seed += 1;
    assert_ne!(seeded.hash(), base.hash());
    assert_eq!(base.hash_hex().len(), 16);
}

#[test]
fn a_partial_file_changes_only_its_keys() {
    let dir = common::tempdir();
    let text =
        "[game]\nname = \"go\"\nsize = 7\n\n[search]\nsimulations = 321\nkind = \"gumbel\"\n";
    let path = common::write_file(dir.path(), "run.toml", text);
    let config = resolve(Some(&path), &Overrides::default()).unwrap();
    let mut expected = Config::preset(GameKind::Go, Some(7)).unwrap();
    expected.search.simulations = 321;
    expected.search.kind = SearchKind::Gumbel;
    assert_eq!(config, expected);
}

#[test]
fn unknown_keys_are_named() {
    let err = error_of("[search]\nsimulatons = 3\n", &go_flags());
    assert!(
        err.contains("simulatons") && err.contains("search"),
        "{err}"
    );
    let err = error_of("[serch]\nsimulations = 3\n", &go_flags());
    assert!(err.contains("serch"), "{err}");
}

#[test]
fn bad_values_are_named() {
    let err = error_of("[search]\nsimulations = \"many\"\n", &go_flags());
    assert!(err.contains("search.simulations"), "{err}");
    let err = error_of("[search]\nkind = \"alphabeta\"\n", &go_flags());
    assert!(
        err.contains("search.kind") && err.contains("alphabeta"),
        "{err}"
    );
    let err = error_of("[search]\nc_puct = -1.0\n", &go_flags());
    assert!(err.contains("search.c_puct = -1"), "{err}");
    let err = error_of("[search]\nfork_fraction = 1.0\n", &go_flags());
    assert!(
        err.contains("search.fork_fraction = 1: must be in [0, 1)"),
        "{err}"
    );
    let err = error_of("[game]\nname = \"chess\"\n", &Overrides::default());
    assert!(err.contains("game.name") && err.contains("chess"), "{err}");
}

#[test]
fn a_decay_over_the_budget_needs_one() {
    let over_budget = "[run]\niterations = 0\n[training]\nlr_schedule = \"cosine\"\n\
                       lr_decay_iterations = 0\n";
    let err = error_of(over_budget, &go_flags());
    assert!(
        err.contains("training.lr_decay_iterations = 0") && err.contains("budget"),
        "{err}"
    );
    let dir = common::tempdir();
    let path = common::write_file(dir.path(), "run.toml", over_budget);
    let hours = Overrides {
        hours: Some(2.0),
        ..go_flags()
    };
    assert_eq!(resolve(Some(&path), &hours).unwrap().run.hours, 2.0);
    let step = "[training]\nlr_schedule = \"step\"\nlr_decay_iterations = 0\n";
    let err = error_of(step, &go_flags());
    assert!(err.contains("must be at least 1"), "{err}");
}

#[test]
fn syntax_errors_give_the_line() {
    let err = error_of("[search]\nsimulations = 3\nc_puct = = 2\n", &go_flags());
    assert!(err.contains("line 3"), "{err}");
}

#[test]
fn flags_win_over_the_file() {
    let dir = common::tempdir();
    let text = "[game]\nname = \"go\"\nsize = 7\nkomi = 5.5\n\n[run]\nseed = 9\nhours = 2.0\n\n\
                [selfplay]\nthreads = 4\ngames_per_iteration = 11\n";
    let path = common::write_file(dir.path(), "run.toml", text);
    let flags = Overrides {
        size: Some(9),
        komi: Some(6.5),
        iterations: Some(12),
        threads: Some(1),
        seed: Some(3),
        ..Overrides::default()
    };
    let c = resolve(Some(&path), &flags).unwrap();
    assert_eq!((c.game.size, c.game.komi), (9, 6.5));
    assert_eq!((c.run.iterations, c.run.hours, c.run.seed), (12, 0.0, 3));
    assert_eq!(c.selfplay.threads, 1);
    assert_eq!(
        c.selfplay.games_per_iteration, 11,
        "unflagged keys keep the file's value"
    );
    // The size flag picks the preset: 9x9 Go gets the large network.
    assert_eq!(
        c.network,
        Config::preset(GameKind::Go, Some(9)).unwrap().network
    );
}

#[test]
fn a_game_flag_drops_the_files_board() {
    let dir = common::tempdir();
    let path = common::write_file(dir.path(), "run.toml", "[game]\nname = \"go\"\nsize = 7\n");
    let flags = Overrides {
        game: Some(GameKind::TicTacToe),
        ..Overrides::default()
    };
    let c = resolve(Some(&path), &flags).unwrap();
    assert_eq!(c, Config::preset(GameKind::TicTacToe, None).unwrap());
}

#[test]
fn bad_flags_are_blamed_on_the_flag() {
    let flags = Overrides {
        threads: Some(0),
        ..go_flags()
    };
    let err = resolve(None, &flags).unwrap_err().to_string();
    assert!(err.starts_with("--threads 0:"), "{err}");
    let flags = Overrides {
        game: Some(GameKind::Connect4),
        komi: Some(1.0),
        ..Overrides::default()
    };
    assert!(
        resolve(None, &flags)
            .unwrap_err()
            .to_string()
            .contains("--komi")
    );
    let err = resolve(None, &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("--game"), "{err}");
}

#[test]
fn a_missing_file_is_named() {
    let err = resolve(Some(Path::new("/nonexistent/run.toml")), &go_flags()).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/run.toml"));
}

#[test]
fn section_helpers_follow_their_definitions() {
    let c = Config::preset(GameKind::Connect4, None).unwrap();
    let r = &c.replay;
    assert_eq!(r.window_size(0), r.window_min);
    assert_eq!(r.window_size(2), r.window_min + 2 * r.window_growth);
    assert_eq!(r.window_size(u64::MAX), r.window_max);
    let mut t = c.training.clone();
    t.lr_schedule = LrSchedule::Step;
    t.lr_decay_iterations = 10;
    t.lr_decay_factor = 0.5;
    assert_eq!(t.learning_rate_at(9, 0.0), t.learning_rate);
    assert_eq!(t.learning_rate_at(25, 0.0), t.learning_rate * 0.25);
    t.lr_schedule = LrSchedule::Cosine;
    assert!((t.learning_rate_at(5, 0.0) - t.learning_rate * 0.75).abs() < 1e-12);
    assert!((t.learning_rate_at(99, 0.0) - t.learning_rate * 0.5).abs() < 1e-12);
    // Over the whole budget: the share spent, not the iteration, moves the cosine.
    t.lr_decay_iterations = 0;
    assert!((t.learning_rate_at(99, 0.5) - t.learning_rate * 0.75).abs() < 1e-12);
    assert!((t.learning_rate_at(0, 1.0) - t.learning_rate * 0.5).abs() < 1e-12);
    t.train_ratio = 4.0;
    t.batch_size = 128;
    assert_eq!(t.steps_for(1000), 32); // ceil(4000 / 128)
    t.value_target_mix = 0.25;
    assert_eq!(t.value_target(1.0, -1.0), 0.5);
    t.checkpoint_every = 5;
    assert!(t.is_checkpoint(4) && !t.is_checkpoint(5));
}

#[test]
fn go_inputs_are_read_checked_and_hashed() {
    let dir = common::tempdir();
    let text = "[game]\nname = \"go\"\nsize = 7\n\n[game.inputs]\nkomi = true\nliberties = true\nkomi_spread = 2.0\n";
    let path = common::write_file(dir.path(), "run.toml", text);
    let config = resolve(Some(&path), &Overrides::default()).unwrap();
    let inputs = config.game.inputs;
    assert!(inputs.komi && inputs.liberties && inputs.komi_spread == 2.0);
    let plain = Config::preset(GameKind::Go, Some(7)).unwrap();
    assert!(plain.game.inputs.is_plain());
    assert_ne!(
        config.hash(),
        plain.hash(),
        "the inputs change what a run learns"
    );
    // Written back, the section survives; a plain config writes none.
    let back = Config::from_toml(&config.to_toml(), Path::new("x.toml")).unwrap();
    assert_eq!(back, config);
    assert!(!plain.to_toml().contains("inputs"));
    // A spread the network cannot see, a negative one and inputs for another game are refused.
    let spread = "[game]\nname = \"go\"\n[game.inputs]\nkomi_spread = 1.0\n";
    assert!(error_of(spread, &Overrides::default()).contains("needs inputs.komi"));
    let negative = "[game]\nname = \"go\"\n[game.inputs]\nkomi = true\nkomi_spread = -1.0\n";
    assert!(error_of(negative, &Overrides::default()).contains("game.inputs"));
    let other = "[game]\nname = \"connect4\"\n[game.inputs]\nliberties = true\n";
    assert!(error_of(other, &Overrides::default()).contains("inputs apply to go only"));
}

#[test]
fn the_auxiliary_heads_are_read_weighted_and_go_only() {
    let dir = common::tempdir();
    let text = "[network]\nownership = true\nscore = true\n\n[training]\nownership_weight = 1.0\n";
    let path = common::write_file(dir.path(), "run.toml", text);
    let config = resolve(Some(&path), &go_flags()).unwrap();
    assert!(config.network.ownership && config.network.score);
    assert_eq!(config.training.ownership_weight, 1.0);
    let plain = Config::preset(GameKind::Go, None).unwrap();
    assert!(!plain.network.ownership && !plain.network.score);
    assert_ne!(
        config.hash(),
        plain.hash(),
        "the heads change what a run learns"
    );
    let back = Config::from_toml(&config.to_toml(), Path::new("x.toml")).unwrap();
    assert_eq!(back, config);
    // A plain network writes no head keys, so its architecture reads as before.
    assert!(!plain.to_toml().contains("ownership ="));

    let other = "[game]\nname = \"connect4\"\n[network]\nownership = true\n";
    let err = error_of(other, &Overrides::default());
    assert!(
        err.contains("network.ownership = true: needs a game with territory"),
        "{err}"
    );
    let negative = "[training]\nscore_weight = -1.0\n";
    assert!(error_of(negative, &go_flags()).contains("training.score_weight = -1"));
}
