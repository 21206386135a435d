//! `arena curve RUN_DIR`: a run's learning curve on solved positions: the share of optimal
//! moves of its checkpoints, raw policy and with search, against training core-hours.
//!
//! Writes `RUN_DIR/accuracy.csv` (one row per checkpoint, policy and set) and one chart per
//! policy in `RUN_DIR/plots/accuracy/` (a line per set). The (checkpoint, policy, set) jobs run
//! on the rayon pool, one player each.

use std::path::{Path, PathBuf};

use clap::builder::RangedU64ValueParser;
use rayon::prelude::*;
use rzero_engine::atomic;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::report::plot::line_chart;
use rzero_engine::report::progress;
use rzero_engine::run::RunDir;
use rzero_engine::run::checkpoints::{self, Checkpoint, every_nth};
use rzero_engine::run::metrics::IterationMetrics;

use crate::analysis::accuracy::{ProblemSet, Score, connect4_sets, score, tictactoe_set};
use crate::analysis::error::AnalysisError;
use crate::games::ArenaGame;
use crate::spec::PlayerSpec;

/// What to measure: the flags of `arena curve`.
#[derive(Clone, Debug, clap::Args)]
pub struct CurveOptions {
    /// The run directory (tic-tac-toe or connect-four).
    pub run: PathBuf,
    /// Measure every N-th checkpoint only (the latest always).
    #[arg(long, default_value_t = 1, value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    pub every: usize,
    /// Simulations per move of the searching player (the raw policy is always measured too).
    #[arg(long, default_value_t = 400, value_parser = clap::value_parser!(u32).range(1..))]
    pub sims: u32,
    /// Connect-four: the sets, comma-separated (default: all six, easiest first).
    #[arg(long, value_delimiter = ',')]
    pub sets: Vec<String>,
    /// Connect-four: the first this many positions of each set.
    #[arg(long, default_value_t = 100)]
    pub positions: usize,
    /// Connect-four: read the sets from this folder (default: the copies compiled in).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Show a progress bar.
    #[arg(skip = true)]
    pub progress: bool,
}

/// One checkpoint's score with one policy on one set.
#[derive(Clone, Debug)]
pub struct CurvePoint {
    /// The checkpoint's iteration.
    pub iteration: u64,
    /// Training core-hours up to it (NaN if the run's metrics lack it).
    pub core_hours: f64,
    /// Simulations per move; 0 is the raw policy.
    pub sims: u32,
    /// The result.
    pub score: Score,
}

/// What the curve measured and wrote.
#[derive(Debug)]
pub struct CurveReport {
    /// Every point, by checkpoint, then policy, then set.
    pub points: Vec<CurvePoint>,
    /// The CSV file.
    pub csv: PathBuf,
    /// The charts written, or why none could be.
    pub plots: Result<Vec<PathBuf>, AnalysisError>,
}

/// Measures the curve, the networks on `device`, and writes its CSV and charts.
pub fn run_curve(options: &CurveOptions, device: &Device) -> Result<CurveReport, AnalysisError> {
    let run = RunDir::open(&options.run)?;
    let checkpoints = every_nth(checkpoints::list(&run.checkpoints_dir())?, options.every);
    let metrics = checkpoints::metrics_of(&run, &checkpoints)?;
    let points = match checkpoints[0].meta.game.as_str() {
        "tictactoe" => measure(&checkpoints, &metrics, &[tictactoe_set()?], options, device)?,
        "connect4" => {
            let sets = connect4_sets(options.data.as_deref(), &options.sets, options.positions)?;
            measure(&checkpoints, &metrics, &sets, options, device)?
        }
        other => {
            return Err(AnalysisError::Unsolved {
                run: options.run.clone(),
                game: other.into(),
            });
        }
    };
    let csv = run.root().join("accuracy.csv");
    atomic::write(&csv, to_csv(&points).as_bytes()).map_err(|source| AnalysisError::Write {
        path: csv.clone(),
        source,
    })?;
    let plots = plot(&run.plots_dir().join("accuracy"), &points, options.sims);
    Ok(CurveReport { points, csv, plots })
}

/// Scores each checkpoint's raw policy and search on every set.
fn measure<G: ArenaGame>(
    checkpoints: &[Checkpoint],
    metrics: &[IterationMetrics],
    sets: &[ProblemSet<G>],
    options: &CurveOptions,
    device: &Device,
) -> Result<Vec<CurvePoint>, AnalysisError> {
    let jobs: Vec<(usize, u32, usize)> = (0..checkpoints.len())
        .flat_map(|c| [0, options.sims].map(|sims| (c, sims)))
        .flat_map(|(c, sims)| (0..sets.len()).map(move |s| (c, sims, s)))
        .collect();
    let bar = progress::bar(
        jobs.len() as u64,
        options.progress,
        "curve [{bar:30}] {pos}/{len} checkpoint x policy x set, ETA {eta}",
    );
    let points = jobs
        .par_iter()
        .map(|&(c, sims, s)| {
            let text = format!("az:{}:sims={sims}", checkpoints[c].dir.display());
            let spec: PlayerSpec = text.parse()?;
            let score = score(&spec, &sets[s], false, device)?;
            bar.inc(1);
            Ok(CurvePoint {
                iteration: metrics[c].iteration,
                core_hours: metrics[c].core_hours,
                sims,
                score,
            })
        })
        .collect::<Result<Vec<_>, AnalysisError>>();
    bar.finish_and_clear();
    points
}

/// A policy's name: `raw` or `sims=N`.
fn policy(sims: u32) -> String {
    if sims == 0 {
        "raw".into()
    } else {
        format!("sims={sims}")
    }
}

/// The points as CSV, one row each.
pub fn to_csv(points: &[CurvePoint]) -> String {
    let mut out = String::from("iteration,core_hours,policy,set,hits,total,share\n");
    for p in points {
        let s = &p.score;
        out += &format!(
            "{},{},{},{},{},{},{}\n",
            p.iteration,
            p.core_hours,
            policy(p.sims),
            s.set,
            s.hits,
            s.total,
            s.share()
        );
    }
    out
}

/// A table with a row per checkpoint and policy and a column per set (percent optimal).
pub fn table(points: &[CurvePoint]) -> String {
    let sets = distinct(points.iter().map(|p| p.score.set.clone()));
    let mut out = format!("{:>9} {:>8} {:>9}", "iteration", "core-h", "policy");
    for set in &sets {
        out += &format!(" {:>10}", set.split(' ').next().unwrap_or(set));
    }
    out.push('\n');
    let rows = distinct(points.iter().map(|p| (p.iteration, p.sims)));
    for (iteration, sims) in rows {
        let row: Vec<&CurvePoint> = points
            .iter()
            .filter(|p| (p.iteration, p.sims) == (iteration, sims))
            .collect();
        out += &format!(
            "{iteration:>9} {:>8.3} {:>9}",
            row[0].core_hours,
            policy(sims)
        );
        for set in &sets {
            match row.iter().find(|p| &p.score.set == set) {
                Some(p) => out += &format!(" {:>9.1}%", 100.0 * p.score.share()),
                None => out += &format!(" {:>10}", "-"),
            }
        }
        out.push('\n');
    }
    out
}

/// The distinct values of `items` in first-seen order.
fn distinct<T: PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut seen = Vec::new();
    for item in items {
        if !seen.contains(&item) {
            seen.push(item);
        }
    }
    seen
}

/// One chart per policy: a line per set, share of optimal moves against core-hours.
fn plot(dir: &Path, points: &[CurvePoint], sims: u32) -> Result<Vec<PathBuf>, AnalysisError> {
    std::fs::create_dir_all(dir).map_err(|source| AnalysisError::Folder {
        path: dir.into(),
        source,
    })?;
    let sets = distinct(points.iter().map(|p| p.score.set.clone()));
    let charts = [
        (0, "raw.png", "Optimal moves, raw policy".to_string()),
        (
            sims,
            "search.png",
            format!("Optimal moves, search ({sims} sims)"),
        ),
    ];
    charts
        .into_iter()
        .map(|(sims, file, title)| {
            let lines: Vec<(String, Vec<(f64, f64)>)> = sets
                .iter()
                .map(|set| {
                    let line = points
                        .iter()
                        .filter(|p| p.sims == sims && &p.score.set == set)
                        .filter(|p| p.core_hours.is_finite())
                        .map(|p| (p.core_hours, p.score.share()))
                        .collect();
                    (set.clone(), line)
                })
                .collect();
            let path = dir.join(file);
            let axes = (
                title.as_str(),
                "training core-hours",
                "share of optimal moves",
            );
            line_chart(&path, axes, &lines, Some(0.0..1.0))?;
            Ok(path)
        })
        .collect()
}
