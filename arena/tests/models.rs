//! Every shipped model: its files name its game and fit that game's network shape, it beats
//! `random` in a short match, and the binaries a user runs play it by default (`play` in the
//! terminal and over GTP).

use crate::support::{match_options, play, stderr, stdout};
use rzero_arena::games::{self, ArenaGame, GameChoice, WithGame};
use rzero_arena::matches::run_match;
use rzero_arena::models::{MODELS, ShippedModel, default_player, strongest, unpack};
use rzero_arena::players::network::load_network;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::read_meta;

/// Loads `model` for `start`'s game and plays it against `random`.
struct Check(&'static ShippedModel);

impl<G: ArenaGame> WithGame<G> for Check {
    type Output = ();

    fn run(self, start: G) {
        let model = self.0;
        let dir = unpack(model).unwrap();
        let meta = read_meta(&dir).unwrap();
        assert_eq!(meta.game, model.game, "{}", model.name);
        let (net, trained) = load_network(&dir, &start, &Device::flex())
            .unwrap_or_else(|e| panic!("{}: {e}", model.name));
        assert_eq!(
            net.config().num_actions,
            start.num_actions(),
            "{}",
            model.name
        );
        let seen = start.for_network(&trained);
        assert_eq!(net.config().input, seen.shape(), "{}", model.name);

        let out = tempfile::tempdir().unwrap();
        let spec = format!("az:{}:sims=64", dir.display());
        let options = match_options(&[&spec, "random"], 10, &out.path().join("m.jsonl"));
        let report = run_match(&start, &options).unwrap();
        let score: f64 = report.records.iter().map(|r| r.score_a).sum::<f64>() / 10.0;
        let lost = report.records.iter().any(|r| r.score_a == 0.0);
        assert!(
            score >= 0.8 && !lost,
            "{} scores {score} against random",
            model.name
        );
    }
}

fn game_of(model: &ShippedModel) -> GameChoice {
    games::choose(model.game.parse().unwrap(), Some(model.size), None).unwrap()
}

#[test]
fn every_shipped_model_loads_fits_its_game_and_beats_random() {
    assert!(!MODELS.is_empty(), "models ship");
    for model in MODELS {
        game_of(model).run(Check(model));
    }
}

#[test]
fn play_uses_the_strongest_model_in_the_terminal_and_over_gtp() {
    for model in MODELS
        .iter()
        .filter(|m| strongest(&game_of(m)).unwrap().name == m.name)
    {
        let spec = default_player(&game_of(model)).unwrap();
        assert!(spec.starts_with("az:"), "{spec}");
        assert!(spec.ends_with(model.options), "{spec}");

        let size = model.size.to_string();
        let game = ["--game", model.game, "--size", &size];
        let result = play(&game, "help\nquit\n");
        assert!(result.status.success(), "{}", stderr(&result));
        let result = play(&[&["--gtp"], &game[..]].concat(), "genmove b\nquit\n");
        assert!(result.status.success(), "{}", stderr(&result));
        let text = stdout(&result);
        assert!(
            text.starts_with("= ") && text.len() > 3,
            "{}: {text}",
            model.name
        );
    }
}

#[test]
fn a_model_serves_only_its_own_board() {
    for size in 5..=9 {
        let game = games::choose(rzero_games::GameKind::Go, Some(size), None).unwrap();
        let spec = default_player(&game).unwrap();
        match strongest(&game) {
            Some(model) => assert!(spec.ends_with(model.options) && model.size == size),
            None => assert!(spec.starts_with("mcts:"), "{size}x{size}: {spec}"),
        }
    }
}
