//! `arena review`: the mistakes in played games, found by a perfect judge.
//!
//! Each judged move is compared with the best outcome class its mover could still reach (win,
//! draw or loss with perfect play from then on): a move that gives up a win or a draw is a
//! mistake. A rating says how often a player loses; this says whether its losses were thrown
//! away or lost from the start, and where. Tic-tac-toe is judged by minimax, connect-four by the
//! solver. Random opening plies are not judged; connect-four's first plies take the solver
//! minutes, so `from_ply` can skip more. [`by_opening`] splits the players' scores by what the
//! opening handed them.

mod by_opening;
mod judge;
mod replay;

use std::collections::{BTreeMap, HashMap};

use rayon::prelude::*;
use rzero_engine::report::progress;
use rzero_engine::{Action, Game};
use rzero_games::connect4::{Connect4, Outcome};
use rzero_games::tictactoe::TicTacToe;
use statrs::statistics::{Data, Median};

use crate::analysis::error::AnalysisError;
use crate::formats::records::{GameRecord, Side};

pub use by_opening::{OpeningSplit, split_report};
pub use judge::Judged;
use replay::{mover, name, parse_move};

/// A move that gave up a win or a draw.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Mistake {
    /// The mover's spec.
    pub player: String,
    /// The move's ply, counted from 1 at the start of the game (opening plies included).
    pub ply: usize,
    /// The moves before it, as the game writes them.
    pub line: Vec<String>,
    /// The move played.
    pub played: String,
    /// The best outcome the mover could keep.
    pub kept: Outcome,
    /// The outcome after the move.
    pub got: Outcome,
    /// The moves that kept `kept`.
    pub best: Vec<String>,
}

/// One game's judged moves and mistakes.
#[derive(Clone, Debug, Default)]
struct GameReview {
    /// Judged moves per side (A, B).
    judged: [usize; 2],
    mistakes: Vec<Mistake>,
}

/// Judges the players' moves of `record` from the 0-based ply `from_ply` on.
fn review_game<G: Judged>(
    judge: &mut G::Judge,
    record: &GameRecord,
    from_ply: usize,
) -> Result<GameReview, AnalysisError> {
    let mut game = G::default();
    let mut review = GameReview::default();
    // After a move that keeps a win, every reply loses: the judge need not look.
    let mut lost = false;
    for (ply, text) in record.moves.iter().enumerate() {
        let action = parse_move(&game, record, ply)?;
        if ply >= from_ply.max(record.opening.len()) {
            let side = mover(record, ply);
            review.judged[side as usize] += 1;
            if !std::mem::take(&mut lost) {
                let Verdict { got, kept, best } = judge_move(judge, &game, action)?;
                lost = got == Outcome::Win;
                if got < kept {
                    review.mistakes.push(Mistake {
                        player: name(record, side).to_string(),
                        ply: ply + 1,
                        line: record.moves[..ply].to_vec(), // the opening included
                        played: text.to_string(),
                        kept,
                        got,
                        best,
                    });
                }
            }
        }
        game.play(action);
    }
    Ok(review)
}

/// What one move kept, for its mover.
struct Verdict {
    /// The outcome class after the move.
    got: Outcome,
    /// The best class the mover could keep.
    kept: Outcome,
    /// The moves that keep `kept`, when the move did not (empty otherwise).
    best: Vec<String>,
}

/// Judges `action` in `game`.
fn judge_move<G: Judged>(
    judge: &mut G::Judge,
    game: &G,
    action: Action,
) -> Result<Verdict, AnalysisError> {
    let outcomes = G::move_outcomes(judge, game)?;
    let kept = outcomes.iter().map(|m| m.1).max().unwrap_or(Outcome::Loss);
    let got = outcomes
        .iter()
        .find(|m| m.0 == action)
        .map_or(Outcome::Loss, |m| m.1);
    let keeping = outcomes.iter().filter(|m| got < kept && m.1 == kept);
    let best = keeping.map(|m| game.action_name(m.0)).collect();
    Ok(Verdict { got, kept, best })
}

/// What the review found for one player.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlayerReview {
    /// The player's spec.
    pub player: String,
    /// Games played.
    pub games: usize,
    /// Games lost.
    pub losses: usize,
    /// Lost games in which it made a mistake (the rest were lost before judging began).
    pub thrown: usize,
    /// Moves judged.
    pub judged: usize,
    /// Mistakes by kind: win to draw, win to loss, draw to loss.
    pub mistakes: [usize; 3],
    /// The ply of its first mistake in each game that has one.
    pub first_plies: Vec<usize>,
}

impl PlayerReview {
    /// All its mistakes.
    pub fn total(&self) -> usize {
        self.mistakes.iter().sum()
    }
}

/// The kind index of a mistake in [`PlayerReview::mistakes`].
fn kind(m: &Mistake) -> usize {
    match (m.kept, m.got) {
        (Outcome::Win, Outcome::Draw) => 0,
        (Outcome::Win, _) => 1,
        _ => 2,
    }
}

/// The review of a set of games.
#[derive(Clone, Debug, Default)]
pub struct Review {
    /// Per player, in order of first appearance.
    pub players: Vec<PlayerReview>,
    /// Every mistake, in game order.
    pub mistakes: Vec<Mistake>,
}

/// Judges every game of `records` (all of game `G`) on the rayon pool, from `from_ply` on.
pub fn review<G: Judged>(
    records: &[GameRecord],
    from_ply: usize,
    show_progress: bool,
) -> Result<Review, AnalysisError> {
    let bar = progress::bar(
        records.len() as u64,
        show_progress,
        "{msg} [{bar:30}] {pos}/{len}, ETA {eta}",
    );
    bar.set_message("judging games");
    let games: Vec<GameReview> = records
        .par_iter()
        .map_init(G::judge, |judge, record| {
            let r = review_game::<G>(judge, record, from_ply);
            bar.inc(1);
            r
        })
        .collect::<Result<_, AnalysisError>>()?;
    bar.finish_and_clear();
    Ok(tally(records, games))
}

/// Sums the games' reviews per player.
fn tally(records: &[GameRecord], games: Vec<GameReview>) -> Review {
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut review = Review::default();
    for (record, game) in records.iter().zip(games) {
        for side in [Side::A, Side::B] {
            let player = name(record, side).to_string();
            let i = *index.entry(player.clone()).or_insert_with(|| {
                review.players.push(PlayerReview {
                    player: player.clone(),
                    ..Default::default()
                });
                review.players.len() - 1
            });
            let p = &mut review.players[i];
            let own: Vec<&Mistake> = game
                .mistakes
                .iter()
                .filter(|m| m.player == player)
                .collect();
            let score_a = record.outcome.score_for_a(record.first_mover);
            let lost = score_a == if side == Side::A { 0.0 } else { 1.0 };
            p.games += 1;
            p.losses += usize::from(lost);
            p.thrown += usize::from(lost && !own.is_empty());
            p.judged += game.judged[side as usize];
            own.iter().for_each(|m| p.mistakes[kind(m)] += 1);
            p.first_plies.extend(own.first().map(|m| m.ply));
        }
        review.mistakes.extend(game.mistakes);
    }
    review
}

/// The median of `values` (0 when empty).
fn median(values: &[usize]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    Data::new(values.iter().map(|&v| v as f64).collect::<Vec<_>>()).median()
}

/// Each distinct mistake (same player, line and move) with how often it was made, most often
/// first, then earliest.
fn repeated(mistakes: &[Mistake]) -> Vec<(&Mistake, usize)> {
    let mut counts: BTreeMap<&Mistake, usize> = BTreeMap::new();
    mistakes
        .iter()
        .for_each(|m| *counts.entry(m).or_default() += 1);
    let mut repeated: Vec<_> = counts.into_iter().collect();
    repeated.sort_by_key(|&(m, n)| (std::cmp::Reverse(n), m.ply));
    repeated
}

/// The review as text: a table per player, then the `top` most repeated mistakes.
pub fn report(review: &Review, top: usize) -> String {
    let mut out = format!(
        "{:<40} {:>6} {:>6} {:>7} {:>7} {:>9} {:>5} {:>5} {:>5} {:>9}\n",
        "Player", "Games", "Lost", "Thrown", "Judged", "Mistakes", "W>D", "W>L", "D>L", "1st ply"
    );
    for p in &review.players {
        out += &format!(
            "{:<40} {:>6} {:>6} {:>7} {:>7} {:>9} {:>5} {:>5} {:>5} {:>9.1}\n",
            p.player,
            p.games,
            p.losses,
            p.thrown,
            p.judged,
            p.total(),
            p.mistakes[0],
            p.mistakes[1],
            p.mistakes[2],
            median(&p.first_plies)
        );
    }
    out += "Thrown: lost games with a mistake of the loser's; 1st ply: median ply of a game's first mistake.\n";
    let repeated = repeated(&review.mistakes);
    if !repeated.is_empty() {
        out += &format!("\nMost repeated mistakes (of {}):\n", review.mistakes.len());
    }
    for (m, n) in repeated.into_iter().take(top) {
        out += &format!(
            "{n:>4}x  {}  ply {}  after {}: played {} ({:?} -> {:?}), best {}\n",
            m.player,
            m.ply,
            m.line.join(" "),
            m.played,
            m.kept,
            m.got,
            m.best.join(" ")
        );
    }
    out
}

/// Connect-four's default first judged ply (1-based): the solver takes about a second a position
/// at ply 7 and half a minute at ply 5.
pub const CONNECT4_FROM_PLY: usize = 7;

/// Reviews `records`, which must all be of one solved game, from the 1-based ply `from_ply`
/// (default: every ply in tic-tac-toe, [`CONNECT4_FROM_PLY`] in connect-four).
pub fn review_records(
    records: &[GameRecord],
    from_ply: Option<usize>,
    show_progress: bool,
) -> Result<Review, AnalysisError> {
    let skip = |default: usize| from_ply.unwrap_or(default).max(1) - 1;
    match solved_game(records)? {
        SolvedGame::TicTacToe => review::<TicTacToe>(records, skip(1), show_progress),
        SolvedGame::Connect4 => review::<Connect4>(records, skip(CONNECT4_FROM_PLY), show_progress),
    }
}

/// Splits each player's score in `records` (all of one solved game) by the class of the
/// position its random opening handed it (connect-four's two-ply openings take the solver about
/// half a minute each).
pub fn split_records(
    records: &[GameRecord],
    show_progress: bool,
) -> Result<Vec<OpeningSplit>, AnalysisError> {
    match solved_game(records)? {
        SolvedGame::TicTacToe => by_opening::split::<TicTacToe>(records, show_progress),
        SolvedGame::Connect4 => by_opening::split::<Connect4>(records, show_progress),
    }
}

/// A game with a perfect judge.
enum SolvedGame {
    TicTacToe,
    Connect4,
}

/// The one solved game that all of `records` are of.
fn solved_game(records: &[GameRecord]) -> Result<SolvedGame, AnalysisError> {
    let game = &records.first().ok_or(AnalysisError::NoGames)?.game;
    if let Some(other) = records.iter().find(|r| &r.game != game) {
        return Err(AnalysisError::MixedGames(game.clone(), other.game.clone()));
    }
    match game.as_str() {
        TicTacToe::NAME => Ok(SolvedGame::TicTacToe),
        Connect4::NAME => Ok(SolvedGame::Connect4),
        other => Err(AnalysisError::NoJudge(other.into())),
    }
}
