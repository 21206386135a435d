//! A shipped network plays one game against itself with PUCT search, printing each move and
//! the result: what loading a checkpoint and searching with its network take.
//!
//! `cargo run --release -p rzero-engine --example network_game [-- CHECKPOINT_DIR]`; the
//! checkpoint defaults to the shipped connect-four model, and any of `arena/models/` plays.

use std::error::Error;
use std::path::{Path, PathBuf};

use rzero_engine::Game;
use rzero_engine::bot::{Bot, MctsBot};
use rzero_engine::network::{DeviceChoice, EvalOptions, InferenceNet, NetEvaluator, checkpoint};
use rzero_engine::search::SearchConfig;
use rzero_games::{GameChoice, GameKind, WithGame};

/// One game from `start`, the network of the checkpoint at `.0` choosing both sides' moves.
struct SelfPlay(PathBuf);

impl<G: Game> WithGame<G> for SelfPlay {
    type Output = Result<(), Box<dyn Error>>;

    fn run(self, start: G) -> Self::Output {
        let device = DeviceChoice::Cpu.open()?;
        let meta = checkpoint::read_meta(&self.0)?;
        let (net, _) = checkpoint::load(&self.0, &start, &meta.net, &device)?;
        let net = InferenceNet::from_net(&net, &device);
        let evaluator = NetEvaluator::new(net, &start, EvalOptions::default())?;
        let mut bot = MctsBot::new("puct", SearchConfig::puct(200), evaluator)?;
        let mut game = start;
        while !game.status().is_over() {
            let action = bot.choose(&game)?.action;
            println!("{:?} plays {}", game.to_move(), game.action_name(action));
            bot.observe(&game, action);
            game.play(action);
        }
        println!("{game}\nresult: {:?}", game.status());
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../arena/models/connect4");
    let dir = std::env::args_os().nth(1).map_or(shipped, PathBuf::from);
    let meta = checkpoint::read_meta(&dir)?;
    let kind: GameKind = meta.game.parse()?;
    // The Go configuration the network was trained on; `{}` (the other games') reads as Go's
    // default, which they ignore.
    let go = serde_json::from_value(meta.game_config)?;
    GameChoice::new(kind, go)?.run(SelfPlay(dir))
}
