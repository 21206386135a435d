//! `selfplay`: trains an AlphaZero network by self-play.
//!
//! ```text
//! selfplay start --game <tictactoe|connect4|go> [--size N] [--komi K] --out RUN_DIR
//!          [--config FILE.toml] [--iterations N | --hours H] [--threads T] [--seed S]
//!          [--device DEVICE]
//! selfplay resume RUN_DIR [--iterations N | --hours H] [--threads T] [--device DEVICE]
//! selfplay td0 --out DIR [--games N] [--alpha A] [--epsilon E] [--eval-every N] [--seed S]
//! selfplay plot RUN_DIR
//! selfplay learner --run URL [--game G ... as a start] [--work DIR] [--max-staleness N]
//!          [--lease-seconds S]
//! selfplay actor --run URL [--id NAME] [--games N] [--chunks N] [--threads T] [--cache DIR]
//! ```
//!
//! `selfplay --game ... --out RUN_DIR`, with no subcommand, is shorthand for `selfplay start`.
//!
//! A URL is a folder (a path or `file://`), `s3://bucket/prefix`, `gs://bucket/prefix` or
//! `az://container/prefix`; endpoints and credentials come from the `AWS_*`, `GOOGLE_*` and
//! `AZURE_*` variables (docs/scaleout.md).
//!
//! Every failure is one line, `selfplay: ...`, and a non-zero exit status (2 for bad usage).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Parser, Subcommand};
use rzero_engine::cli::{FAILURE, USAGE, fail, parse_or_exit};
use rzero_engine::network::DeviceChoice;
use rzero_engine::network::device::DEVICE_HELP;
use rzero_engine::td::TdConfig;
use rzero_selfplay::app::{self, Command};
use rzero_selfplay::scaleout::{ActorOptions, LearnerOptions};
use rzero_selfplay::td0::TdRun;
use rzero_selfplay::{GameKind, Overrides};

/// Trains an AlphaZero network by self-play, in a run directory that can be resumed. Without a
/// subcommand, the flags are `start`'s: `selfplay --game G --out RUN_DIR` starts a run.
#[derive(Parser, Debug)]
#[command(name = "selfplay", version, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Sub>,
    /// `start`'s flags, given without the subcommand.
    #[command(flatten)]
    start: StartArgs,
}

/// Starting a run.
#[derive(Args, Debug)]
struct StartArgs {
    /// Run directory to create (must not exist, or be empty).
    #[arg(long, value_name = "RUN_DIR")]
    out: Option<PathBuf>,
    #[command(flatten)]
    define: DefineArgs,
}

/// What a new run is: its game, configuration, budget and seed.
#[derive(Args, Debug)]
struct DefineArgs {
    /// Game to train: tictactoe, connect4 or go (or set [game] name in --config).
    #[arg(long)]
    game: Option<GameKind>,
    /// Board size (Go: 2..=19, presets tuned for 5..=9).
    #[arg(long)]
    size: Option<usize>,
    /// Komi (Go only).
    #[arg(long, allow_negative_numbers = true)]
    komi: Option<f64>,
    /// TOML file over the game's preset; it may set only some keys.
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
    #[command(flatten)]
    budget: BudgetArgs,
    /// Seed of every random stream.
    #[arg(long)]
    seed: Option<u64>,
}

/// How long a run goes, on how many threads and on which device: what may change when it is
/// resumed.
#[derive(Args, Debug)]
struct BudgetArgs {
    /// Stop after this many iterations in total.
    #[arg(long, conflicts_with = "hours")]
    iterations: Option<u64>,
    /// Wall-time limit in hours, in total (no iteration starts that would overrun it).
    #[arg(long)]
    hours: Option<f64>,
    /// Worker threads.
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, value_name = "DEVICE", help = DEVICE_HELP)]
    device: Option<DeviceChoice>,
}

#[derive(Subcommand, Debug)]
enum Sub {
    /// Create a run in RUN_DIR and train it (the default: the subcommand may be left out).
    Start(StartArgs),
    /// Continue the run in RUN_DIR (its game, size, komi and seed are the run's).
    Resume {
        /// The run directory.
        #[arg(value_name = "RUN_DIR")]
        dir: PathBuf,
        #[command(flatten)]
        budget: BudgetArgs,
    },
    /// Sutton & Barto's tabular TD(0) on tic-tac-toe, measured against the exact solver.
    Td0 {
        /// The run directory (a rerun with the same one continues its table).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Games to train in all.
        #[arg(long, default_value_t = 50_000)]
        games: u64,
        /// Step size alpha, in (0, 1].
        #[arg(long, default_value_t = 0.1)]
        alpha: f32,
        /// Chance of an exploratory move, in [0, 1].
        #[arg(long, default_value_t = 0.1)]
        epsilon: f32,
        /// Measure against the solver (and save) every this many games.
        #[arg(long, default_value_t = 1_000)]
        eval_every: u64,
        /// Seed of the moves and ties.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Write PNG charts of a run's metrics into RUN_DIR/plots.
    Plot {
        /// The run directory.
        #[arg(value_name = "RUN_DIR")]
        dir: PathBuf,
    },
    /// Train a run shared with actors: create it in URL (or resume it), take in the actors'
    /// games, publish checkpoints and metrics. One learner per run.
    Learner {
        /// The run: a folder, file://PATH, s3://BUCKET/PREFIX, gs://BUCKET/PREFIX or
        /// az://CONTAINER/PREFIX.
        #[arg(long, value_name = "URL")]
        run: String,
        /// A new run's definition (on resuming only the budget and threads may be given).
        #[command(flatten)]
        define: DefineArgs,
        /// Local working copy of the run (default: under the temporary folder).
        #[arg(long, value_name = "DIR")]
        work: Option<PathBuf>,
        /// Skip games played by a network more than this many iterations old.
        #[arg(long, default_value_t = 4)]
        max_staleness: u64,
        /// Seconds the lease outlives a learner that stopped renewing it.
        #[arg(long, default_value_t = 30.0)]
        lease_seconds: f64,
    },
    /// Play games for a run shared with a learner, with its latest checkpoint, until the
    /// run's budget is spent.
    Actor(ActorOptions),
}

fn main() -> ExitCode {
    rzero_engine::network::tune_allocator();
    // SAFETY: first thing in main, before any thread starts.
    unsafe { rzero_engine::network::device::keep_burn_default_on_cpu() };
    let cli: Cli = parse_or_exit("selfplay");
    let command = match command(cli) {
        Ok(command) => command,
        Err(message) => return fail("selfplay", &message, USAGE),
    };
    match app::execute(command, true) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail("selfplay", &e.to_string(), FAILURE),
    }
}

fn command(cli: Cli) -> Result<Command, String> {
    match cli.command {
        None => start_command(cli.start),
        Some(Sub::Start(start)) => start_command(start),
        Some(Sub::Resume { dir, budget }) => Ok(Command::Resume {
            dir,
            overrides: budget.overrides(),
        }),
        Some(Sub::Plot { dir }) => Ok(Command::Plot { dir }),
        Some(Sub::Learner {
            run,
            define,
            work,
            max_staleness,
            lease_seconds,
        }) => {
            if !(lease_seconds.is_finite() && lease_seconds >= 1.0) {
                return Err(format!(
                    "--lease-seconds {lease_seconds} must be at least 1"
                ));
            }
            Ok(Command::Learner(LearnerOptions {
                run,
                work,
                config_file: define.config.clone(),
                overrides: define.overrides(),
                max_staleness,
                lease_ttl: Duration::from_secs_f64(lease_seconds),
            }))
        }
        Some(Sub::Actor(options)) => Ok(Command::Actor(options)),
        Some(Sub::Td0 {
            out,
            games,
            alpha,
            epsilon,
            eval_every,
            seed,
        }) => td_command(TdRun {
            out,
            games,
            eval_every,
            config: TdConfig { alpha, epsilon },
            seed,
        }),
    }
}

impl BudgetArgs {
    /// The flags over a configuration that these set.
    fn overrides(self) -> Overrides {
        Overrides {
            iterations: self.iterations,
            hours: self.hours,
            threads: self.threads,
            device: self.device,
            ..Overrides::default()
        }
    }
}

impl DefineArgs {
    /// The flags over a configuration that these set.
    fn overrides(self) -> Overrides {
        Overrides {
            game: self.game,
            size: self.size,
            komi: self.komi,
            seed: self.seed,
            ..self.budget.overrides()
        }
    }
}

fn start_command(start: StartArgs) -> Result<Command, String> {
    let out = start.out.ok_or(
        "pass --out RUN_DIR to start a run, or use `resume RUN_DIR`, `learner`, `actor`, `td0` \
         or `plot RUN_DIR` (see --help)",
    )?;
    Ok(Command::Start {
        out,
        config_file: start.define.config.clone(),
        overrides: start.define.overrides(),
    })
}

/// Checks the TD(0) values that the flags' types do not.
fn td_command(task: TdRun) -> Result<Command, String> {
    let TdConfig { alpha, epsilon } = task.config;
    if !(alpha > 0.0 && alpha <= 1.0) {
        return Err(format!("--alpha {alpha} is not in (0, 1]"));
    }
    if !(0.0..=1.0).contains(&epsilon) {
        return Err(format!("--epsilon {epsilon} is not in [0, 1]"));
    }
    if task.eval_every == 0 {
        return Err("--eval-every must be at least 1".into());
    }
    Ok(Command::Td(task))
}
