//! `play`: a person plays the engine in the terminal, or the engine speaks GTP (`--gtp`).
//!
//! With no arguments: connect-four against the strongest player available (the shipped model;
//! for boards without one, rollout UCT at about a second a move). The first line names the
//! opponent (on stderr under `--gtp`, where stdout is the protocol's). Works over a plain pipe:
//! when stdin is not a terminal each input line is echoed, so a transcript reads well.

use std::error::Error;
use std::io::{self, IsTerminal};
use std::process::ExitCode;
use std::time::Duration;

use clap::{Parser, ValueEnum};
use rzero_arena::games::{self, ArenaGame, GameChoice, WithGame};
use rzero_arena::gtp::server::{DeadStones, ServeOptions, serve};
use rzero_arena::models::{default_player, strongest};
use rzero_arena::players::build;
use rzero_arena::players::network::resolve_checkpoint;
use rzero_arena::spec::{AZ_SIMS, Kind, MCTS_SIMS, PlayerSpec};
use rzero_arena::terminal::{TerminalOptions, play_in_terminal};
use rzero_engine::Player;
use rzero_engine::cli::{FAILURE, fail, parse_or_exit};
use rzero_engine::network::DeviceChoice;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::read_meta;
use rzero_engine::network::device::DEVICE_HELP;
use rzero_games::GameKind;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Color {
    First,
    Second,
}

/// Play tic-tac-toe, connect-four or Go against rzero in the terminal, or serve GTP.
#[derive(Parser, Debug)]
#[command(name = "play", version, about)]
struct Cli {
    /// tictactoe, connect4 or go.
    #[arg(long, default_value = "connect4")]
    game: GameKind,
    /// Go board size (default 9).
    #[arg(long)]
    size: Option<usize>,
    /// Go komi (default: the komi the shipped model of the board was trained at, 9 on 7x7; 7.5
    /// where none ships or with --player).
    #[arg(long, allow_negative_numbers = true)]
    komi: Option<f32>,
    /// The engine's player spec (default: the strongest available for the game).
    #[arg(long, value_name = "SPEC")]
    player: Option<String>,
    /// The side you play (first moves first).
    #[arg(long, value_enum, default_value = "first")]
    color: Color,
    /// Speak GTP v2 on stdin/stdout instead of the terminal game.
    #[arg(long)]
    gtp: bool,
    /// Under --gtp, search on the opponent's time (until its move arrives).
    #[arg(long, requires = "gtp")]
    ponder: bool,
    /// Under --gtp, how final_score and final_status_list judge dead stones: by random playouts,
    /// or by the player's ownership head where its network has one (see docs/arena.md for how
    /// each agrees with GNU Go).
    #[arg(long, value_enum, default_value_t, requires = "gtp")]
    dead_stones: DeadStones,
    /// Base seed of the engine's games.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long, value_name = "DEVICE", default_value_t, help = DEVICE_HELP)]
    device: DeviceChoice,
}

/// The terminal game or the GTP server, for the chosen game.
struct Play {
    spec: PlayerSpec,
    /// The line naming the opponent.
    opponent: String,
    gtp: bool,
    ponder: bool,
    dead_stones: DeadStones,
    human: Player,
    seed: u64,
    device: Device,
}

impl<G: ArenaGame> WithGame<G> for Play {
    type Output = Result<(), Box<dyn Error>>;

    fn run(self, start: G) -> Result<(), Box<dyn Error>> {
        let mut engine = build(&self.spec, &start, &self.device)?;
        let (stdin, stdout) = (io::stdin(), io::stdout());
        let done = if self.gtp {
            eprintln!("{}", self.opponent);
            let input = io::BufReader::new(io::stdin());
            let options = ServeOptions {
                seed: self.seed,
                ponder: self.ponder,
                dead_stones: self.dead_stones,
            };
            serve(start, engine, options, input, stdout.lock())
        } else {
            println!("{}", self.opponent);
            let options = TerminalOptions {
                human: self.human,
                echo: !stdin.is_terminal(),
                seed: self.seed,
            };
            play_in_terminal(start, engine.as_mut(), options, stdin.lock(), stdout.lock())
        };
        Ok(done?)
    }
}

fn run(cli: Cli) -> Result<(), Box<dyn Error>> {
    let mut game = games::choose(cli.game, cli.size, cli.komi)?;
    let default = cli.player.is_none();
    if default && cli.komi.is_none() {
        // The shipped model plays where it was measured: 7x7's fair komi for go7.
        if let Some(komi) = strongest(&game).and_then(|m| m.komi()) {
            game = games::choose(cli.game, cli.size, Some(komi))?;
        }
    }
    let text = match cli.player {
        Some(text) => text,
        None => default_player(&game)?,
    };
    let spec: PlayerSpec = text.parse()?;
    if spec.kind == Kind::Human {
        return Err("--player human: the engine must be a program".into());
    }
    let human = match cli.color {
        Color::First => Player::First,
        Color::Second => Player::Second,
    };
    let opponent = opponent(&spec, &game, default);
    game.run(Play {
        spec,
        opponent,
        gtp: cli.gtp,
        ponder: cli.ponder,
        dead_stones: cli.dead_stones,
        human,
        seed: cli.seed,
        device: cli.device.open()?,
    })
}

/// `Playing against ...`: the shipped model or checkpoint with its iteration, rollout UCT, each
/// with its budget a move, or the spec as given. `default`: the spec is `play`'s own choice.
fn opponent(spec: &PlayerSpec, game: &GameChoice, default: bool) -> String {
    let what = match &spec.kind {
        Kind::Az { path, sims, .. } => {
            let name = match strongest(game) {
                Some(model) if default => model.name.to_string(),
                _ => path.display().to_string(),
            };
            let iteration = resolve_checkpoint(path)
                .ok()
                .and_then(|dir| read_meta(&dir).ok())
                .map(|meta| format!("iteration {}, ", meta.iteration))
                .unwrap_or_default();
            format!(
                "az:{name} ({iteration}{})",
                budget(*sims, spec.time, AZ_SIMS)
            )
        }
        Kind::Mcts { sims, .. } => {
            let why = if default {
                let size = game.size();
                format!("; no model ships for {} {size}x{size}", game.name())
            } else {
                String::new()
            };
            format!("rollout UCT ({}{why})", budget(*sims, spec.time, MCTS_SIMS))
        }
        Kind::Solver => "the perfect solver".into(),
        _ => spec.text.clone(),
    };
    format!("Playing against {what}")
}

/// A search's budget a move: its simulations, its time, or the raw policy.
fn budget(sims: Option<u32>, time: Option<Duration>, default: u32) -> String {
    match (sims, time) {
        (Some(0), _) => "raw policy, no search".into(),
        (Some(n), Some(t)) => format!("{:.1} s or {n} simulations a move", t.as_secs_f64()),
        (None, Some(t)) => format!("{:.1} s a move", t.as_secs_f64()),
        (sims, None) => format!("{} simulations a move", sims.unwrap_or(default)),
    }
}

fn main() -> ExitCode {
    rzero_engine::network::tune_allocator();
    // SAFETY: first thing in main, before any thread starts.
    unsafe { rzero_engine::network::device::keep_burn_default_on_cpu() };
    match run(parse_or_exit("play")) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => fail("play", &message.to_string(), FAILURE),
    }
}
