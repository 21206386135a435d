//! A match worker thread: takes games off the shared queue, plays them with players it builds
//! once and reuses, and sends back complete records.

use std::collections::hash_map::Entry;
use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Condvar, Mutex, MutexGuard};

use rzero_engine::contest::{Ending, Loss, Played, Seats, play_game, play_on};
use rzero_engine::{Game, Player, Status, parse_legal};

use super::error::MatchError;
use super::options::MatchOptions;
use crate::formats::records::{Counts, EndReason, GameRecord, Outcome, Side};
use crate::formats::sgf::SgfError;
use crate::games::ArenaGame;
use crate::matches::openings::random_opening;
use crate::matches::schedule::{Job, mix};
use crate::players::{Contestant, build};

/// A game the worker finished: its record and, for games that have one, its SGF.
pub struct Finished {
    /// The record to append.
    pub record: GameRecord,
    /// The SGF text, or why it could not be written.
    pub sgf: Option<Result<String, SgfError>>,
}

/// The games left, handed out so that at most `limit` are played and not yet saved: a worker
/// waits for the results to be saved before it starts another game, so a match stopped by its
/// SPRT plays no games beyond the decision (however fast games are and slow the disk).
pub struct Gate {
    state: Mutex<(VecDeque<Job>, usize)>,
    ready: Condvar,
    limit: usize,
}

impl Gate {
    /// Hands out `jobs`, at most `limit` unsaved at a time.
    pub fn new(jobs: VecDeque<Job>, limit: usize) -> Gate {
        Gate {
            state: Mutex::new((jobs, 0)),
            ready: Condvar::new(),
            limit,
        }
    }

    fn lock(&self) -> MutexGuard<'_, (VecDeque<Job>, usize)> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The next game, once fewer than `limit` are unsaved; `None` when none is left or `stop`.
    fn take(&self, stop: &AtomicBool) -> Option<Job> {
        let mut state = self.lock();
        loop {
            if stop.load(Ordering::Relaxed) {
                return None;
            }
            if state.1 < self.limit {
                let job = state.0.pop_front()?;
                state.1 += 1;
                return Some(job);
            }
            state = self.ready.wait(state).unwrap_or_else(|e| e.into_inner());
        }
    }

    /// A game's result was saved (or dropped): another may start.
    pub fn saved(&self) {
        let mut state = self.lock();
        state.1 = state.1.saturating_sub(1);
        self.ready.notify_all();
    }
}

/// What a worker needs to know about the match.
pub struct Context<'a, G> {
    /// The start position.
    pub start: &'a G,
    /// The match settings.
    pub options: &'a MatchOptions,
    /// The match's id.
    pub match_id: &'a str,
    /// The games left to play.
    pub gate: &'a Gate,
    /// Raised to stop: workers abandon the game in progress.
    pub stop: &'a AtomicBool,
}

/// Players of one worker, keyed by player index; a player paired with itself gets a second
/// instance (`true`).
type Roster<G> = HashMap<(usize, bool), Box<dyn Contestant<G>>>;

/// Plays games until the queue is empty or `stop` is raised; a player that cannot be built
/// stops the worker with an error message.
pub fn work<G: ArenaGame>(cx: &Context<'_, G>, results: Sender<Result<Finished, MatchError>>) {
    let mut seats: Roster<G> = HashMap::new();
    while let Some(job) = cx.gate.take(cx.stop) {
        let outcome = play_job(cx, &mut seats, &job);
        let message = match outcome {
            Ok(Some(finished)) => Ok(finished),
            Ok(None) => break,
            Err(e) => Err(e),
        };
        let failed = message.is_err();
        if results.send(message).is_err() || failed {
            break;
        }
    }
}

fn play_job<G: ArenaGame>(
    cx: &Context<'_, G>,
    seats: &mut Roster<G>,
    job: &Job,
) -> Result<Option<Finished>, MatchError> {
    let keys = [(job.a, false), (job.b, job.a == job.b)];
    for key in keys {
        if let Entry::Vacant(slot) = seats.entry(key) {
            let spec = &cx.options.players[key.0];
            slot.insert(build(spec, cx.start, &cx.options.device)?);
        }
    }
    let mut a = seats.remove(&keys[0]).expect("built above");
    let mut b = seats.remove(&keys[1]).expect("built above");
    let opening = random_opening(
        cx.start,
        cx.options.openings,
        mix(cx.options.seed, job.opening),
    );
    let seed = |player: usize, role: u64| {
        let base = cx.options.players[player].seed.unwrap_or(0);
        mix(mix(base, job.index), role)
    };
    let (sa, sb) = (seed(job.a, 0), seed(job.b, 1));
    let (mut board, seeds): (Seats<'_, G>, _) = if job.a_first {
        ([&mut *a, &mut *b], [sa, sb])
    } else {
        ([&mut *b, &mut *a], [sb, sa])
    };
    let played = play_game(cx.start, &opening, again(&mut board), seeds, cx.stop)
        .and_then(|played| cleaned_up(cx.start, played, &mut board, cx.stop));
    let finished = played.map(|(played, cleanup)| {
        let mut record = record(cx, job, opening.len(), &played);
        if let Ending::Rules(_) = played.ending {
            let engine = board.iter_mut().find_map(|p| p.final_count(&played.end));
            record.counts = counts(&played.end, engine, cleanup, cx.options.seed);
        }
        let sgf = played.end.sgf(&record);
        Finished { record, sgf }
    });
    seats.insert(keys[0], a);
    seats.insert(keys[1], b);
    Ok(finished)
}

/// `board` lent to one more call.
fn again<'s, G>(board: &'s mut Seats<'_, G>) -> Seats<'s, G> {
    let [first, second] = board;
    [&mut **first, &mut **second]
}

/// KGS's cleanup phase. GNU Go passes with its opponent's dead stones still on the board, which
/// the rules' count takes for alive, so the rules and GNU Go can name different winners. When
/// the players end a game by passing and an engine knows `kgs-genmove_cleanup`, play resumes
/// from the position before the two passes (they leave the game), the engine capturing every
/// stone it finds dead and the other player moving as usual, until two passes again; Go's ply
/// cap ends a cleanup as it ends any game, so none can loop. KGS resumes only when the players
/// dispute the dead stones; here every game an engine can clean up is cleaned up: dead stones
/// left on the board make the rules' count differ from the engine's even where both name the
/// same winner, and a clean board costs the engine only its pass. Returns the game as finally
/// played and, where there was a cleanup, the moves before the first passes; `None` when stopped.
fn cleaned_up<G: ArenaGame>(
    start: &G,
    played: Played<G>,
    board: &mut Seats<'_, G>,
    stop: &AtomicBool,
) -> Option<(Played<G>, Option<usize>)> {
    let passed = matches!(played.ending, Ending::Rules(_)) && played.end.passed_out();
    let resume = played.moves.len().checked_sub(2).filter(|_| passed);
    let before = resume.and_then(|n| replayed(start, &played.moves[..n]));
    let (Some(resume), Some(before)) = (resume, before) else {
        return Some((played, None));
    };
    // Both are asked, so that two engines both clean up.
    let mut cleaning = false;
    for player in board.iter_mut() {
        cleaning |= player.clean_up();
    }
    if !cleaning {
        return Some((played, None));
    }
    for (player, by) in board.iter_mut().zip([Player::First, Player::Second]) {
        if let Err(f) = player.undo(2) {
            let ending = Ending::Lost { by, why: f.into() };
            return Some((Played { ending, ..played }, None));
        }
    }
    let mut moves = played.moves;
    moves.truncate(resume);
    let resumed = Played {
        moves,
        end: before,
        ending: Ending::Rules(Status::Ongoing),
    };
    let played = play_on(resumed, again(board), stop)?;
    Some((played, Some(resume)))
}

/// `start` after `moves`, in the game's notation; `None` where one is not legal.
fn replayed<G: Game>(start: &G, moves: &[String]) -> Option<G> {
    let mut game = start.clone();
    for name in moves {
        let action = parse_legal(&game, name).ok()?;
        game.play(action);
    }
    Some(game)
}

/// The counts of a game played out to `end`, for games that are scored: the rules', rzero's
/// `final_score` (seeded by `seed`), the `engine`'s own, and where a `cleanup` began.
fn counts<G: ArenaGame>(
    end: &G,
    engine: Option<String>,
    cleanup: Option<usize>,
    seed: u64,
) -> Option<Counts> {
    Some(Counts {
        rules: end.rules_score()?,
        estimate: end.scored_end(seed, None)?.score,
        engine,
        cleanup,
    })
}

/// The record of a finished game.
fn record<G: ArenaGame>(
    cx: &Context<'_, G>,
    job: &Job,
    opening: usize,
    played: &Played<G>,
) -> GameRecord {
    let first_mover = if job.a_first { Side::A } else { Side::B };
    let side_of = |p: Player| match (p, first_mover) {
        (Player::First, s) => s,
        (Player::Second, Side::A) => Side::B,
        (Player::Second, Side::B) => Side::A,
    };
    let outcome = match played.ending.status() {
        Status::Won(Player::First) => Outcome::FirstMoverWin,
        Status::Won(Player::Second) => Outcome::SecondMoverWin,
        _ => Outcome::Draw,
    };
    let reason = match &played.ending {
        Ending::Rules(_) => EndReason::Normal,
        Ending::Lost { by, why } => {
            let by = side_of(*by);
            match why {
                Loss::Illegal(m) => EndReason::IllegalMove {
                    by,
                    r#move: m.clone(),
                },
                Loss::Crash(message) => EndReason::Crash {
                    by,
                    message: message.clone(),
                },
                Loss::Timeout => EndReason::Time { by },
                Loss::Resign => EndReason::Resignation { by },
            }
        }
    };
    let players = &cx.options.players;
    let seconds = [job.a, job.b]
        .iter()
        .filter_map(|&i| players[i].time)
        .map(|t| t.as_secs_f64())
        .reduce(f64::max);
    GameRecord {
        match_id: cx.match_id.to_string(),
        game_index: job.index,
        game: G::NAME.to_string(),
        config: serde_json::to_value(cx.start.config()).unwrap_or_default(),
        player_a: players[job.a].text.clone(),
        player_b: players[job.b].text.clone(),
        first_mover,
        opening: played.moves[..opening.min(played.moves.len())].to_vec(),
        moves: played.moves.clone(),
        outcome,
        score_a: outcome.score_for_a(first_mover),
        reason,
        seconds_per_move: seconds,
        counts: None,
    }
}
