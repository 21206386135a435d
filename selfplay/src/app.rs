//! The commands behind the command line: start a run, resume one, plot one, play or train
//! for a scaled-out run.

use std::path::PathBuf;

use rzero_engine::oracle::Oracle;
use rzero_engine::report::plot;
use rzero_engine::run::RunDir;
use rzero_games::{GameChoice, WithAnyGame, WithGame};

use crate::budget::RunBudget;
use crate::config::{self, Config, ConfigError, Overrides};
use crate::error::Error;
use crate::iteration::AlphaZero;
use crate::progress::Progress;
use crate::rundir;
use crate::scaleout::{self, ActorOptions, LearnerOptions};
use crate::td0::{self, TdRun};
use crate::training_loop::{self, Publish, TrainingRun};

/// What `selfplay` was asked to do.
#[derive(Clone, PartialEq, Debug)]
pub enum Command {
    /// Create a run in `out` and train it.
    Start {
        /// The run directory to create.
        out: PathBuf,
        /// A (partial) TOML config laid over the game's preset.
        config_file: Option<PathBuf>,
        /// Flags over the file.
        overrides: Overrides,
    },
    /// Continue the run in `dir`.
    Resume {
        /// The run directory.
        dir: PathBuf,
        /// Budget and thread flags (the game, size, komi and seed must match the run).
        overrides: Overrides,
    },
    /// Train the tabular TD(0) baseline (tic-tac-toe).
    Td(TdRun),
    /// Draw the charts of the run in `dir`.
    Plot {
        /// The run directory.
        dir: PathBuf,
    },
    /// Play games for a scaled-out run.
    Actor(ActorOptions),
    /// Train a scaled-out run.
    Learner(LearnerOptions),
}

/// Carries out `command`; `progress` turns the terminal progress bars on. Messages for the user
/// go to stderr, the paths of written charts to stdout.
pub fn execute(command: Command, progress: bool) -> Result<(), Error> {
    match command {
        Command::Start {
            out,
            config_file,
            overrides,
        } => {
            let config = config::resolve(config_file.as_deref(), &overrides)?;
            // A device that cannot be opened fails before the run directory exists.
            config.run.device.open()?;
            let run = rundir::create(&out, &config)?;
            eprintln!(
                "selfplay: created run {} ({}, config hash {})",
                out.display(),
                config.game.name,
                config.hash_hex()
            );
            let state = rundir::initial_state(&config);
            train(TrainingRun { run, config, state }, progress)
        }
        Command::Resume { dir, overrides } => {
            // ... and before the run's config records it.
            if let Some(device) = overrides.device {
                device.open()?;
            }
            let resumed = rundir::resume(&dir, &overrides)?;
            for path in &resumed.cleaned {
                eprintln!("selfplay: removed stale temporary file {}", path.display());
            }
            if resumed.state.config_hash != resumed.config.hash_hex() {
                eprintln!(
                    "selfplay: warning: {} was edited since the run started (hash {} -> {})",
                    resumed.run.config_path().display(),
                    resumed.state.config_hash,
                    resumed.config.hash_hex()
                );
            }
            eprintln!(
                "selfplay: resuming {} at iteration {}",
                dir.display(),
                resumed.state.iteration + 1
            );
            let training_run = TrainingRun {
                run: resumed.run,
                config: resumed.config,
                state: resumed.state,
            };
            train(training_run, progress)
        }
        Command::Td(task) => {
            let scores = td0::run(&task, progress)?;
            if let Some(last) = scores.last() {
                eprintln!(
                    "selfplay: td0: {} games, {} states, optimal moves in {:.2}% of positions, \
                     {} losses to perfect play; table in {}",
                    last.games,
                    last.states,
                    100.0 * last.optimal_share,
                    last.losses,
                    task.out.join(rzero_engine::td::TABLE_FILE).display()
                );
            } else {
                eprintln!(
                    "selfplay: td0: nothing to do: the table has {} games",
                    task.games
                );
            }
            Ok(())
        }
        Command::Plot { dir } => {
            let run = RunDir::open(&dir)?;
            for path in plot::plot_run(&run)? {
                println!("{}", path.display());
            }
            Ok(())
        }
        Command::Actor(options) => scaleout::run_actor(options),
        Command::Learner(options) => scaleout::run_learner(options, progress),
    }
}

/// Runs `job`, work that needs the configured game's type (a [`WithGame`] for every
/// `G: Oracle`), on the game `config` names.
pub(crate) fn for_game(
    config: &Config,
    job: impl WithAnyGame<Result<(), Error>>,
) -> Result<(), Error> {
    GameChoice::new(config.game.name, config.go_config())
        .map_err(|e| ConfigError::Invalid(e.to_string()))?
        .run(job)
}

/// Trains the run's game in this process.
fn train(training_run: TrainingRun, progress: bool) -> Result<(), Error> {
    let config = training_run.config.clone();
    for_game(
        &config,
        SingleProcess {
            training_run,
            progress,
        },
    )
}

/// A single-process run: self-play and training here, nothing shared.
struct SingleProcess {
    training_run: TrainingRun,
    progress: bool,
}

impl<G: Oracle> WithGame<G> for SingleProcess {
    type Output = Result<(), Error>;

    fn run(self, game: G) -> Result<(), Error> {
        let training_run = self.training_run;
        let checkpoint = training_run.run.state_checkpoint(&training_run.state)?;
        let alphazero = AlphaZero::new(&game, &training_run.config, checkpoint.as_deref())?;
        run_training_loop(
            &game,
            training_run,
            alphazero,
            &mut training_loop::Alone,
            self.progress,
        )
    }
}

/// Runs the training loop on `training_run` with `alphazero` until its budget is spent, handing
/// what it writes to `publish`; says what it did.
pub(crate) fn run_training_loop<G: Oracle>(
    game: &G,
    mut training_run: TrainingRun,
    mut alphazero: AlphaZero<G>,
    publish: &mut dyn Publish,
    visible: bool,
) -> Result<(), Error> {
    let run = &training_run.config.run;
    let mut progress = Progress::new(RunBudget::new(run.iterations, run.hours), visible);
    let result = training_loop::drive_shared(
        game,
        &mut training_run,
        &mut alphazero,
        &mut progress,
        publish,
    );
    progress.clear();
    let ran = result?;
    let done = training_run.state.iteration;
    if ran == 0 {
        eprintln!(
            "selfplay: nothing to do: the budget is spent ({done} iterations); \
             raise it with --iterations or --hours"
        );
    } else {
        eprintln!("selfplay: ran {ran} iterations, {done} in all");
    }
    Ok(())
}
