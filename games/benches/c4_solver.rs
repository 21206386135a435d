//! Connect-four solver speed on Pascal Pons' six benchmark sets: mean, median and max time per
//! position and nodes searched, each position answered from an empty transposition table (the
//! reset is not timed). Every answer is checked against the set's exact score.
//!
//! `cargo bench -p rzero-games --bench c4_solver [-- MAX] [SET...] [MODE] [each]`: at most MAX
//! positions per set (the first ones; by default all of the L2/L3 sets and a prefix of the slower
//! L1 sets), only the named sets (e.g. `Test_L2_R2`) if any are named. MODE is what is asked of
//! the solver: `exact` (the default: the exact score), `outcome` (win, draw or loss only) or
//! `player` (the `solver` player's move: one keeping the outcome, the opening book included;
//! only its outcome is checked here, the move in the tests). `each` prints every position.
//!
//! Times are the thread's CPU time on Linux (`CLOCK_THREAD_CPUTIME_ID`), so a loaded machine
//! slows them less than wall time; the last column gives the wall-clock mean.

#[path = "../tests/connect4_support/mod.rs"]
mod connect4_support;

use std::time::{Duration, Instant};

use connect4_support::{PONS_SETS, PonsCase, pons_set};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rzero_engine::Game;
use rzero_games::connect4::{Connect4, Outcome, Solver};

/// Default positions per set, in `PONS_SETS` order (the L1 sets take seconds per position).
const DEFAULT_LIMITS: [usize; 6] = [1000, 1000, 1000, 1000, 100, 10];

/// What the solver is asked for each position.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Mode {
    Exact,
    Outcome,
    Player,
}

impl Mode {
    fn parse(word: &str) -> Option<Mode> {
        match word {
            "exact" => Some(Mode::Exact),
            "outcome" => Some(Mode::Outcome),
            "player" => Some(Mode::Player),
            _ => None,
        }
    }
}

/// The `solver` player's move, trying columns in a seeded random order as the player does.
fn player_move(solver: &mut Solver, game: &Connect4, rng: &mut SmallRng) -> Option<Outcome> {
    let mut order: Vec<usize> = (0..game.num_actions()).collect();
    order.shuffle(rng);
    solver
        .perfect_move(game, &order)
        .map(|(_, outcome)| outcome)
}

/// Answers `case` as `mode` asks; whether the answer agrees with the set's score.
fn answer(solver: &mut Solver, mode: Mode, case: &PonsCase, rng: &mut SmallRng) -> bool {
    let outcome = Outcome::of_score(case.score);
    match mode {
        Mode::Exact => solver.solve(&case.game) == case.score,
        Mode::Outcome => solver.solve_outcome(&case.game) == outcome,
        Mode::Player => player_move(solver, &case.game, rng) == Some(outcome),
    }
}

/// CPU time of the calling thread, if the system reports it.
fn thread_cpu() -> Option<Duration> {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        #[repr(C)]
        struct Timespec {
            seconds: i64,
            nanos: i64,
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        unsafe extern "C" {
            fn clock_gettime(clock: i32, time: *mut Timespec) -> i32;
        }
        let mut time = Timespec {
            seconds: 0,
            nanos: 0,
        };
        // SAFETY: `time` is a valid, writable timespec (two 64-bit fields on 64-bit Linux).
        let ok = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut time) } == 0;
        ok.then(|| Duration::new(time.seconds as u64, time.nanos as u32))
    }
    #[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
    None
}

/// Timings of one set.
struct SetStats {
    times: Vec<Duration>,
    wall: Duration,
    nodes: u64,
    wrong: usize,
}

fn run_set(solver: &mut Solver, mode: Mode, cases: &[PonsCase], each: bool) -> SetStats {
    let mut stats = SetStats {
        times: Vec::with_capacity(cases.len()),
        wall: Duration::ZERO,
        nodes: 0,
        wrong: 0,
    };
    let mut rng = SmallRng::seed_from_u64(0xC4);
    for case in cases {
        solver.reset();
        let (start, cpu) = (Instant::now(), thread_cpu());
        let right = answer(solver, mode, case, &mut rng);
        let wall = start.elapsed();
        let elapsed = match (cpu, thread_cpu()) {
            (Some(before), Some(after)) => after - before,
            _ => wall,
        };
        if each {
            println!(
                "  {:<14} {:>3} {:>10.3?} {:>12}{}",
                case.moves,
                case.score,
                elapsed,
                solver.nodes(),
                if right { "" } else { "  WRONG" }
            );
        }
        stats.times.push(elapsed);
        stats.wall += wall;
        stats.nodes += solver.nodes();
        stats.wrong += usize::from(!right);
    }
    stats
}

fn main() {
    // `cargo bench` passes flags such as `--bench`: keep the positional arguments.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let limit: Option<usize> = args.iter().find_map(|arg| arg.parse().ok());
    let mode = args
        .iter()
        .find_map(|arg| Mode::parse(arg))
        .unwrap_or(Mode::Exact);
    let each = args.iter().any(|arg| arg == "each");
    let only: Vec<&String> = args
        .iter()
        .filter(|arg| arg.parse::<usize>().is_err() && Mode::parse(arg).is_none() && *arg != "each")
        .collect();
    let mut solver = Solver::new();
    println!("mode: {mode:?}");
    println!(
        "{:<11} {:>9} {:>10} {:>10} {:>10} {:>14} {:>11} {:>6} {:>10}",
        "set", "positions", "mean", "median", "max", "mean nodes", "nodes/s", "wrong", "wall mean"
    );
    let chosen = PONS_SETS.into_iter().zip(DEFAULT_LIMITS);
    for (set, default) in chosen.filter(|(set, _)| only.is_empty() || only.iter().any(|o| set == o))
    {
        let mut cases = pons_set(set);
        cases.truncate(limit.unwrap_or(default));
        let mut stats = run_set(&mut solver, mode, &cases, each);
        let n = stats.times.len().max(1) as f64;
        let total: Duration = stats.times.iter().sum();
        stats.times.sort_unstable();
        let median = stats
            .times
            .get(stats.times.len() / 2)
            .copied()
            .unwrap_or_default();
        let max = stats.times.last().copied().unwrap_or_default();
        println!(
            "{set:<11} {:>9} {:>10} {:>10} {:>10} {:>14.0} {:>11.3e} {:>6} {:>10}",
            stats.times.len(),
            format!("{:.1?}", total.div_f64(n)),
            format!("{median:.1?}"),
            format!("{max:.1?}"),
            stats.nodes as f64 / n,
            stats.nodes as f64 / total.as_secs_f64(),
            stats.wrong,
            format!("{:.1?}", stats.wall.div_f64(n)),
        );
    }
}
