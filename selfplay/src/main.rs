//! `selfplay`: trains an AlphaZero network by self-play.
//!
//! ```text
//! selfplay --game <tictactoe|connect4|go> [--size N] [--komi K] --out RUN_DIR
//!          [--config FILE.toml] [--iterations N | --hours H] [--threads T] [--seed S]
//! selfplay --resume RUN_DIR [--iterations N | --hours H] [--threads T]
//! selfplay --game tictactoe --method td0 --out DIR [--games N] [--alpha A] [--epsilon E]
//!          [--eval-every N] [--seed S]
//! selfplay plot RUN_DIR
//! ```
//!
//! Every failure is one line, `selfplay: ...`, and a non-zero exit status (2 for bad usage).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use rzero_engine::td::TdConfig;
use rzero_selfplay::app::{self, Command};
use rzero_selfplay::td0::TdRun;
use rzero_selfplay::{GameKind, Overrides};

/// Trains an AlphaZero network by self-play, in a run directory that can be resumed.
#[derive(Parser, Debug)]
#[command(name = "selfplay", version, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Sub>,
    /// Game to train (or set [game] name in --config).
    #[arg(long, value_enum)]
    game: Option<GameKind>,
    /// Board size (Go: 2..=19, presets tuned for 5..=9).
    #[arg(long)]
    size: Option<usize>,
    /// Komi (Go only).
    #[arg(long, allow_negative_numbers = true)]
    komi: Option<f64>,
    /// Run directory to create (must not exist, or be empty).
    #[arg(long, value_name = "RUN_DIR", conflicts_with = "resume")]
    out: Option<PathBuf>,
    /// TOML file over the game's preset; it may set only some keys.
    #[arg(long, value_name = "FILE.toml", conflicts_with = "resume")]
    config: Option<PathBuf>,
    /// Stop after this many iterations in total.
    #[arg(long, conflicts_with = "hours")]
    iterations: Option<u64>,
    /// Wall-time limit in hours, in total (no iteration starts that would overrun it).
    #[arg(long)]
    hours: Option<f64>,
    /// Worker threads.
    #[arg(long)]
    threads: Option<usize>,
    /// Seed of every random stream.
    #[arg(long)]
    seed: Option<u64>,
    /// Continue the run in this directory.
    #[arg(long, value_name = "RUN_DIR")]
    resume: Option<PathBuf>,
    /// The learner: AlphaZero, or the tabular TD(0) baseline (tic-tac-toe only).
    #[arg(long, value_enum, default_value = "alphazero")]
    method: Method,
    /// TD(0): games to train in all.
    #[arg(long, default_value_t = 50_000)]
    games: u64,
    /// TD(0): step size alpha, in (0, 1].
    #[arg(long, default_value_t = 0.1)]
    alpha: f32,
    /// TD(0): chance of an exploratory move, in [0, 1].
    #[arg(long, default_value_t = 0.1)]
    epsilon: f32,
    /// TD(0): measure against the solver (and save) every this many games.
    #[arg(long, default_value_t = 1_000)]
    eval_every: u64,
}

/// How `selfplay` learns.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
enum Method {
    /// Self-play with tree search and a network.
    Alphazero,
    /// Sutton & Barto's tabular TD(0) on afterstate values.
    Td0,
}

#[derive(Subcommand, Debug)]
enum Sub {
    /// Write PNG charts of a run's metrics into RUN_DIR/plots.
    Plot {
        /// The run directory.
        #[arg(value_name = "RUN_DIR")]
        dir: PathBuf,
    },
}

fn main() -> ExitCode {
    rzero_engine::network::tune_allocator();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => return fail(&one_line(&e), 2),
    };
    let command = match command(cli) {
        Ok(command) => command,
        Err(message) => return fail(&message, 2),
    };
    match app::execute(command, true) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(&e.to_string(), 1),
    }
}

fn command(cli: Cli) -> Result<Command, String> {
    if cli.method == Method::Td0 {
        return td_command(cli);
    }
    let overrides = Overrides {
        game: cli.game,
        size: cli.size,
        komi: cli.komi,
        iterations: cli.iterations,
        hours: cli.hours,
        threads: cli.threads,
        seed: cli.seed,
    };
    match (cli.command, cli.out, cli.resume) {
        (Some(Sub::Plot { dir }), _, _) => Ok(Command::Plot { dir }),
        (None, Some(out), None) => Ok(Command::Start {
            out,
            config_file: cli.config,
            overrides,
        }),
        (None, None, Some(dir)) => Ok(Command::Resume { dir, overrides }),
        _ => Err(
            "pass --out RUN_DIR to start a run, --resume RUN_DIR to continue one, \
                  or `plot RUN_DIR` (see --help)"
                .into(),
        ),
    }
}

/// `--method td0`: only the TD flags apply.
fn td_command(cli: Cli) -> Result<Command, String> {
    if cli.game.is_some_and(|g| g != GameKind::TicTacToe) {
        return Err("--method td0 learns tic-tac-toe only (--game tictactoe)".into());
    }
    let unused = [
        ("--size", cli.size.is_some()),
        ("--komi", cli.komi.is_some()),
        ("--config", cli.config.is_some()),
        ("--iterations", cli.iterations.is_some()),
        ("--hours", cli.hours.is_some()),
        ("--threads", cli.threads.is_some()),
        ("--resume (rerun with the same --out)", cli.resume.is_some()),
        ("plot", cli.command.is_some()),
    ];
    if let Some((flag, _)) = unused.iter().find(|(_, given)| *given) {
        return Err(format!("{flag} does not apply to --method td0"));
    }
    let out = cli.out.ok_or("--method td0 needs --out DIR")?;
    if !(cli.alpha > 0.0 && cli.alpha <= 1.0) {
        return Err(format!("--alpha {} is not in (0, 1]", cli.alpha));
    }
    if !(0.0..=1.0).contains(&cli.epsilon) {
        return Err(format!("--epsilon {} is not in [0, 1]", cli.epsilon));
    }
    if cli.eval_every == 0 {
        return Err("--eval-every must be at least 1".into());
    }
    Ok(Command::Td(TdRun {
        out,
        games: cli.games,
        eval_every: cli.eval_every,
        config: TdConfig {
            alpha: cli.alpha,
            epsilon: cli.epsilon,
        },
        seed: cli.seed.unwrap_or(1),
    }))
}

/// Clap's message on one line: the error, then its possible values or tip if it has them.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("bad arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let hint = lines.find_map(|l| {
        l.strip_prefix("tip: ")
            .or_else(|| l.strip_prefix('[').and_then(|l| l.strip_suffix(']')))
    });
    match hint {
        Some(hint) => format!("{first} ({hint})"),
        None => first.to_owned(),
    }
}

fn fail(message: &str, code: u8) -> ExitCode {
    eprintln!("selfplay: {message}");
    ExitCode::from(code)
}
