//! `play`: a person plays the engine in the terminal, or the engine speaks GTP (`--gtp`).
//!
//! With no arguments: connect-four against the strongest player available (the shipped model;
//! for boards without one, rollout UCT at about a second a move). Works over a plain pipe: when stdin
//! is not a terminal each input line is echoed, so a transcript reads well.

use std::io::{self, IsTerminal};
use std::process::ExitCode;

use clap::{Parser, ValueEnum};
use rzero_arena::cli::{fail, parse_or_exit};
use rzero_arena::games::{ArenaGame, GameChoice, GameTask};
use rzero_arena::gtp::server::serve;
use rzero_arena::models::default_player;
use rzero_arena::players::build;
use rzero_arena::session::{SessionOptions, run_session};
use rzero_arena::spec::{Kind, PlayerSpec};
use rzero_engine::Player;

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
    game: String,
    /// Go board size (default 9).
    #[arg(long)]
    size: Option<usize>,
    /// Go komi (default 7.5).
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
    /// Base seed of the engine's games.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// The session or the GTP server, for the chosen game.
struct Play {
    spec: PlayerSpec,
    gtp: bool,
    human: Player,
    seed: u64,
}

impl GameTask for Play {
    type Output = Result<(), String>;

    fn run<G: ArenaGame>(self, start: G) -> Result<(), String> {
        let mut engine = build(&self.spec, &start)?;
        let (stdin, stdout) = (io::stdin(), io::stdout());
        let done = if self.gtp {
            serve(start, engine, self.seed, stdin.lock(), stdout.lock())
        } else {
            let options = SessionOptions {
                human: self.human,
                echo: !stdin.is_terminal(),
                seed: self.seed,
            };
            run_session(start, engine.as_mut(), options, stdin.lock(), stdout.lock())
        };
        done.map_err(|e| e.to_string())
    }
}

fn run(cli: Cli) -> Result<(), String> {
    let game = GameChoice::new(&cli.game, cli.size, cli.komi)?;
    let text = match cli.player {
        Some(text) => text,
        None => default_player(&game)?,
    };
    let spec: PlayerSpec = text
        .parse()
        .map_err(|e: rzero_arena::spec::SpecError| e.to_string())?;
    if spec.kind == Kind::Human {
        return Err("--player human: the engine must be a program".into());
    }
    let human = match cli.color {
        Color::First => Player::First,
        Color::Second => Player::Second,
    };
    game.run(Play {
        spec,
        gtp: cli.gtp,
        human,
        seed: cli.seed,
    })
}

fn main() -> ExitCode {
    rzero_engine::network::tune_allocator();
    match run(parse_or_exit("play")) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => fail("play", &message),
    }
}
