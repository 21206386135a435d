//! `arena`: matches between players, their ratings, and the rating ladder of a self-play run.
//!
//! ```text
//! arena match --game G [--size N] [--komi K] --players SPEC SPEC... --out RESULTS.jsonl [options]
//! arena ratings RESULTS.jsonl... [--anchor NAME]
//! arena ladder RUN_DIR [--games N] [--sims N] [--refs SPEC...] [--every N]
//! arena accuracy tictactoe --players SPEC...
//! arena accuracy connect4 --players SPEC... [--sets SET,..] [--positions N] [--data DIR]
//! arena curve RUN_DIR [--every N] [--sims N] [--sets SET,..] [--positions N]
//! arena review RESULTS.jsonl... [--from-ply N] [--top N] [--by-opening]
//! ```
//!
//! `arena --game G ...`, with no subcommand, is shorthand for `arena match --game G ...`.
//! `--device DEVICE` (any command) puts the `az` players' networks on a GPU.

use std::error::Error;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::RangedU64ValueParser;
use clap::{Args, Parser, Subcommand};
use rzero_arena::analysis::AnalysisError;
use rzero_arena::analysis::accuracy::{ProblemSet, connect4_sets, score, tictactoe_set};
use rzero_arena::analysis::curve::{CurveOptions, run_curve, table};
use rzero_arena::analysis::ladder::{LadderOptions, run_ladder};
use rzero_arena::analysis::review::{report, review_records, split_records, split_report};
use rzero_arena::formats::ratings::ratings_table;
use rzero_arena::formats::records::{GameRecord, count_agreement, read_merged};
use rzero_arena::games::{self, ArenaGame};
use rzero_arena::matches::schedule::{Format, pairings};
use rzero_arena::matches::{MatchOptions, MatchTask, SprtOptions};
use rzero_arena::spec::parse_all;
use rzero_engine::cli::{FAILURE, fail, parse_or_exit};
use rzero_engine::network::DeviceChoice;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::device::DEVICE_HELP;
use rzero_games::GameKind;

/// Default games per pairing, and the default cap of an SPRT match.
const GAMES: u64 = 100;
const SPRT_GAME_CAP: u64 = 2000;

/// Play matches between rzero players (and external GTP engines) and rate them.
#[derive(Parser, Debug)]
#[command(
    name = "arena",
    version,
    about,
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// `arena match`'s flags, for the shorthand without the subcommand.
    #[command(flatten)]
    play: MatchArgs,
    #[arg(long, global = true, value_name = "DEVICE", default_value_t, help = DEVICE_HELP)]
    device: DeviceChoice,
}

/// The flags of a match.
#[derive(Args, Debug)]
struct MatchArgs {
    /// tictactoe, connect4 or go.
    #[arg(long, required = true)]
    game: Option<GameKind>,
    /// Go board size (default 9).
    #[arg(long)]
    size: Option<usize>,
    /// Go komi (default 7.5).
    #[arg(long, allow_negative_numbers = true)]
    komi: Option<f32>,
    /// Player specs (see the README): random, mcts[:..], az:PATH[:..], solver, gtp:CMD, human.
    #[arg(long, num_args = 2.., required = true, value_name = "SPEC")]
    players: Vec<String>,
    /// Games per pairing (with --sprt: the cap; default 100, 2000 with --sprt).
    #[arg(long)]
    games: Option<u64>,
    /// Every player against every other (the default).
    #[arg(long, conflicts_with = "gauntlet")]
    round_robin: bool,
    /// The first player against each of the others.
    #[arg(long)]
    gauntlet: bool,
    /// Random first plies of each pair of games (both colours play the same opening).
    #[arg(long, default_value_t = 0)]
    openings: usize,
    /// Games played at once.
    #[arg(long, default_value_t = 1)]
    concurrency: usize,
    /// Stop once an SPRT of the first player against the second decides.
    #[arg(long, value_name = "ELO0,ELO1[,ALPHA,BETA]")]
    sprt: Option<String>,
    /// Feed the SPRT single games instead of game pairs.
    #[arg(long, requires = "sprt")]
    sprt_per_game: bool,
    /// Seed of the openings.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The results file (JSON lines); an existing one is resumed.
    #[arg(long, required = true)]
    out: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// A match between players (also run by these flags without the subcommand).
    Match(MatchArgs),
    /// The share of optimal moves of players on solved positions.
    Accuracy {
        #[command(subcommand)]
        game: AccuracyGame,
    },
    /// A run's learning curve: the share of optimal moves of its checkpoints (raw policy and
    /// search) on solved positions, against training core-hours (table, CSV and charts).
    Curve(CurveOptions),
    /// The ratings table of results files.
    Ratings {
        /// Results files (JSON lines), merged.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The player rated 0 (default: the first player of the first match).
        #[arg(long)]
        anchor: Option<String>,
    },
    /// The mistakes in played games, judged by a perfect player (tic-tac-toe, connect-four): per
    /// player, how many of its losses it threw away and where, and the most repeated mistakes.
    Review {
        /// Results files (JSON lines), merged.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Judge the moves from this ply on (default: 1 in tic-tac-toe, 7 in connect-four, whose
        /// earlier plies take the solver minutes each).
        #[arg(long, value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
        from_ply: Option<usize>,
        /// The most repeated mistakes listed.
        #[arg(long, default_value_t = 10)]
        top: usize,
        /// Also split each player's score by what the random opening handed it: a won, drawn
        /// or lost position (connect-four's two-ply openings take the solver about half a
        /// minute each).
        #[arg(long)]
        by_opening: bool,
    },
    /// Rate every checkpoint of a self-play run against each other and fixed references.
    Ladder(LadderOptions),
}

/// The game of `arena accuracy`, with the flags that apply to it.
#[derive(Subcommand, Debug)]
enum AccuracyGame {
    /// All 4,520 reachable non-terminal tic-tac-toe positions, judged by minimax.
    Tictactoe {
        /// Player specs.
        #[arg(long, num_args = 1.., required = true, value_name = "SPEC")]
        players: Vec<String>,
    },
    /// Pons' connect-four benchmark sets, judged by the solver.
    Connect4 {
        /// Player specs.
        #[arg(long, num_args = 1.., required = true, value_name = "SPEC")]
        players: Vec<String>,
        /// The sets, comma-separated (default: all six, easiest first).
        #[arg(long, value_delimiter = ',')]
        sets: Vec<String>,
        /// The first this many positions of each set.
        #[arg(long, default_value_t = 1000)]
        positions: usize,
        /// Read the sets from this folder (default: the copies compiled in).
        #[arg(long)]
        data: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    rzero_engine::network::tune_allocator();
    // SAFETY: first thing in main, before any thread starts.
    unsafe { rzero_engine::network::device::keep_burn_default_on_cpu() };
    let cli: Cli = parse_or_exit("arena");
    let device = cli.device;
    let result = match cli.command {
        Some(Command::Ratings { files, anchor }) => ratings(&files, anchor.as_deref()),
        Some(Command::Review {
            files,
            from_ply,
            top,
            by_opening,
        }) => review(&files, from_ply, top, by_opening),
        Some(Command::Ladder(options)) => ladder(options, device),
        Some(Command::Accuracy { game }) => accuracy(game, device),
        Some(Command::Curve(options)) => curve(options, device),
        Some(Command::Match(args)) => play_match(args, device),
        None => play_match(cli.play, device),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => fail("arena", &message.to_string(), FAILURE),
    }
}

fn play_match(args: MatchArgs, device: DeviceChoice) -> Result<(), Box<dyn Error>> {
    let kind = args.game.ok_or("--game is required")?;
    let game = games::choose(kind, args.size, args.komi)?;
    let players = parse_all(&args.players)?;
    let device = device.open()?;
    let sprt = match &args.sprt {
        Some(text) => Some(SprtOptions::parse(text, args.sprt_per_game)?),
        None => None,
    };
    let format = if args.gauntlet {
        Format::Gauntlet
    } else {
        Format::RoundRobin
    };
    let default_games = if sprt.is_some() { SPRT_GAME_CAP } else { GAMES };
    let options = MatchOptions {
        pairings: pairings(players.len(), format),
        players,
        games: args.games.unwrap_or(default_games),
        openings: args.openings,
        concurrency: args.concurrency,
        sprt,
        out: args.out.unwrap_or_default(),
        seed: args.seed,
        progress: true,
        device,
    };
    let report = game.run(MatchTask(&options))?;
    println!(
        "match {}: {} games played, {} already in {}",
        report.match_id,
        report.played,
        report.skipped,
        options.out.display()
    );
    match ratings_table(&report.records, None) {
        Ok(table) => print!("{table}"),
        Err(e) => println!("no ratings: {e}"),
    }
    if let Some(sprt) = &report.sprt {
        println!("{}", sprt.line());
    }
    if let Some(agreement) = count_agreement(&report.records) {
        println!("{agreement}");
    }
    Ok(())
}

fn accuracy(game: AccuracyGame, device: DeviceChoice) -> Result<(), Box<dyn Error>> {
    let device = device.open()?;
    match game {
        AccuracyGame::Tictactoe { players } => score_all(&players, &[tictactoe_set()?], &device),
        AccuracyGame::Connect4 {
            players,
            sets,
            positions,
            data,
        } => {
            let sets = connect4_sets(data.as_deref(), &sets, positions)?;
            score_all(&players, &sets, &device)
        }
    }
}

/// Prints one line per player and set.
fn score_all<G: ArenaGame>(
    players: &[String],
    sets: &[ProblemSet<G>],
    device: &Device,
) -> Result<(), Box<dyn Error>> {
    for spec in &parse_all(players)? {
        for set in sets {
            println!("{}", score(spec, set, true, device)?.line());
        }
    }
    Ok(())
}

fn curve(options: CurveOptions, device: DeviceChoice) -> Result<(), Box<dyn Error>> {
    let report = run_curve(&options, &device.open()?)?;
    print!("{}", table(&report.points));
    println!("csv: {}", report.csv.display());
    print_charts(&report.plots);
    Ok(())
}

/// The games of results files, merged; an unfinished last line is skipped with a warning.
fn read_results(files: &[PathBuf]) -> Result<Vec<GameRecord>, Box<dyn Error>> {
    let report = read_merged(files)?;
    for path in &report.truncated {
        eprintln!("arena: {}: skipped an unfinished last line", path.display());
    }
    Ok(report.records)
}

fn ratings(files: &[PathBuf], anchor: Option<&str>) -> Result<(), Box<dyn Error>> {
    print!("{}", ratings_table(&read_results(files)?, anchor)?);
    Ok(())
}

fn review(
    files: &[PathBuf],
    from_ply: Option<usize>,
    top: usize,
    by_opening: bool,
) -> Result<(), Box<dyn Error>> {
    let records = read_results(files)?;
    let review = review_records(&records, from_ply, true)?;
    print!("{}", report(&review, top));
    if by_opening {
        print!("\n{}", split_report(&split_records(&records, true)?));
    }
    Ok(())
}

fn ladder(options: LadderOptions, device: DeviceChoice) -> Result<(), Box<dyn Error>> {
    let report = run_ladder(&options, &device.open()?)?;
    println!(
        "ladder: {} games played, {} already in {}",
        report.matches.played,
        report.matches.skipped,
        report.results.display()
    );
    print!("{}", report.table);
    print_charts(&report.plots);
    Ok(())
}

/// Names the charts written, or says on stderr why there are none.
fn print_charts(plots: &Result<Vec<PathBuf>, AnalysisError>) {
    match plots {
        Ok(files) => files
            .iter()
            .for_each(|f| println!("chart: {}", f.display())),
        Err(e) => eprintln!("arena: no chart: {e}"),
    }
}
