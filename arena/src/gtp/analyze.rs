//! GTP analysis for GUIs: Leela Zero's `lz-analyze` and `lz-genmove_analyze` (Lizzie, Sabaki),
//! KataGo's `kata-analyze` and `kata-genmove_analyze`, and Sabaki's `analyze` and
//! `genmove_analyze` (Leela Zero's format).
//!
//! Arguments: `[COLOR] [INTERVAL] [KEY VALUE]...`, the interval in centiseconds (also as the
//! pair `interval N`); `minmoves N` and `maxmoves N` bound the moves shown; `ownership true`
//! adds KataGo's ownership block to each line. `ownershipStdev`, `movesOwnership`, `pvVisits`
//! and `rootInfo` are accepted and nothing is printed for them. `avoid` and `allow` are refused.
//!
//! The response is `=` (with the id), then one line per interval with an `info` entry per move,
//! best first: `info move D4 visits 10 winrate 5000 prior 1234 order 0 pv D4 C6` (Leela Zero:
//! winrate and prior in 1/10000 as integers) or `info move D4 visits 10 utility 0.0 winrate 0.5
//! prior 0.1234 order 0 pv D4 C6` (KataGo: floats; utility is the value in [-1, 1]), winrates
//! for the side to move. The analysis runs until the next command line arrives; an empty line
//! ends the response. The `genmove` forms search the move's budget instead and end with
//! `play VERTEX`.
//!
//! With a network that has KataGo's auxiliary heads ([`HeadView`]), each entry also has
//! `scoreLead S` after the win rate (KataGo's lines `scoreMean S scoreLead S`): the side to
//! move's expected margin in points after that move, as the score head predicts it for the
//! position the move leads to (the exact count where the move ends the game). KataGo averages
//! its heads over the move's subtree; here each move's is the network's own estimate, read once
//! when the analysis starts. `ownership true` appends `ownership` and one float in [-1, 1] per
//! point for the side to move, row by row from the top left (A9 first on 9x9), from the
//! ownership head on the analysed position.

use std::fmt::Write as _;
use std::io::{self, Write};
use std::time::{Duration, Instant};

use rzero_engine::search::{MoveStats, Search};
use rzero_engine::{AuxiliaryHeads, Game, Player};

use super::error::GtpError;
use super::protocol::{parse_color, response};

/// The tree size (nodes of 32 bytes: 512 MiB) at which a long analysis stops growing the tree.
pub const MAX_ANALYSIS_NODES: usize = 1 << 24;

/// The interval when none is given.
const DEFAULT_INTERVAL: Duration = Duration::from_secs(1);

/// Whose output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dialect {
    /// Leela Zero: winrate and prior as integers in 1/10000.
    Leela,
    /// KataGo: floats in [0, 1], and the utility.
    Kata,
}

/// A parsed analysis command.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Request {
    /// The output format.
    pub dialect: Dialect,
    /// Whether it generates a move (`*genmove_analyze`) rather than analysing until stopped.
    pub genmove: bool,
    /// The side to analyse for (required by the `genmove` forms).
    pub player: Option<Player>,
    /// Time between output lines.
    pub interval: Duration,
    /// Moves shown at least (unvisited ones by prior where too few are visited).
    pub min_moves: usize,
    /// Moves shown at most.
    pub max_moves: usize,
    /// Whether each line ends with the ownership block (KataGo's `ownership true`).
    pub ownership: bool,
}

/// Keys accepted with a boolean whose output this engine does not give (it has no ownership
/// spread and reports no per-move ownership).
const SILENT_KEYS: [&str; 4] = ["ownershipstdev", "movesownership", "pvvisits", "rootinfo"];

impl Request {
    /// The request of a command in `dialect` (generating a move or not) with `args`; the
    /// server's command table says which command is which.
    pub fn new(dialect: Dialect, genmove: bool, args: &[String]) -> Result<Request, GtpError> {
        let mut request = Request {
            dialect,
            genmove,
            player: None,
            interval: DEFAULT_INTERVAL,
            min_moves: 0,
            max_moves: usize::MAX,
            ownership: false,
        };
        request.read_args(args).map(|()| request)
    }

    fn read_args(&mut self, args: &[String]) -> Result<(), GtpError> {
        let mut rest = args;
        if let Some((first, tail)) = rest.split_first()
            && let Some(player) = parse_color(first)
        {
            self.player = Some(player);
            rest = tail;
        }
        if self.genmove && self.player.is_none() {
            return Err(GtpError::InvalidColor);
        }
        if let Some((first, tail)) = rest.split_first()
            && let Ok(cs) = first.parse()
        {
            self.interval = centiseconds(cs);
            rest = tail;
        }
        while let Some((key, tail)) = rest.split_first() {
            let value = tail.first().ok_or(GtpError::Syntax)?;
            let number = || value.parse::<u64>().map_err(|_| GtpError::Syntax);
            match key.to_ascii_lowercase().as_str() {
                "interval" => self.interval = centiseconds(number()?),
                "minmoves" => self.min_moves = usize::try_from(number()?).unwrap_or(usize::MAX),
                "maxmoves" => self.max_moves = usize::try_from(number()?).unwrap_or(usize::MAX),
                "avoid" | "allow" => return Err(GtpError::Unsupported(key.clone())),
                "ownership" => self.ownership = boolean(value)?,
                k if SILENT_KEYS.contains(&k) => {
                    boolean(value)?;
                }
                _ => return Err(GtpError::Syntax),
            }
            rest = &tail[1..];
        }
        Ok(())
    }

    /// One output line: an `info` entry for each move shown, then the ownership block where
    /// asked for and known; empty when no move is shown.
    pub fn info_line<G: Game>(&self, game: &G, moves: &[MoveStats], heads: &HeadView) -> String {
        let visited = moves.iter().take_while(|m| m.visits > 0).count();
        let shown = visited.max(self.min_moves).min(self.max_moves);
        let mut line = String::new();
        for (order, m) in moves.iter().take(shown).enumerate() {
            let winrate = (f64::from(m.q) + 1.0) / 2.0;
            let prior = f64::from(m.prior);
            if !line.is_empty() {
                line.push(' ');
            }
            let vertex = game.action_name(m.action);
            let lead = heads.leads.get(m.action).copied().flatten();
            let _ = match self.dialect {
                Dialect::Leela => write!(
                    line,
                    "info move {vertex} visits {} winrate {}",
                    m.visits,
                    per_10000(winrate)
                ),
                Dialect::Kata => write!(
                    line,
                    "info move {vertex} visits {} utility {:.6} winrate {winrate:.6}",
                    m.visits, m.q
                ),
            };
            if let Some(lead) = lead {
                let _ = match self.dialect {
                    Dialect::Leela => write!(line, " scoreLead {lead:.2}"),
                    Dialect::Kata => write!(line, " scoreMean {lead:.6} scoreLead {lead:.6}"),
                };
            }
            let _ = match self.dialect {
                Dialect::Leela => write!(line, " prior {} order {order} pv", per_10000(prior)),
                Dialect::Kata => write!(line, " prior {prior:.6} order {order} pv"),
            };
            let mut position = game.clone();
            for &action in &m.pv {
                let _ = write!(line, " {}", position.action_name(action));
                position.play(action);
            }
        }
        if let (true, Dialect::Kata, Some(owners)) =
            (self.ownership, self.dialect, &heads.ownership)
            && !line.is_empty()
        {
            line.push_str(" ownership");
            for owner in owners {
                let _ = write!(line, " {owner:.6}");
            }
        }
        line
    }
}

/// `true` or `false`, in any case.
fn boolean(value: &str) -> Result<bool, GtpError> {
    match value.to_ascii_lowercase().as_str() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(GtpError::Syntax),
    }
}

/// What a network's auxiliary heads say about an analysed position, read once when the analysis
/// starts (empty for a player without them).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeadView {
    /// Each point's final owner for the side to move, row by row from the top left (GTP's
    /// top row first), where the player has an ownership head.
    pub ownership: Option<Vec<f32>>,
    /// Per action, the side to move's expected margin in points after it; `None` where unknown.
    pub leads: Vec<Option<f32>>,
}

impl HeadView {
    /// What `heads` (a player's [`rzero_engine::contest::Contestant::heads`]) says about `game`
    /// and the position after each of its legal moves, whose side to move is the opponent. Asks
    /// about `game` alone first, so a player without heads costs nothing more. The ownership
    /// head's cells are row by row from the bottom, as Go's actions are.
    pub fn of<G: Game>(
        game: &G,
        mut heads: impl FnMut(&[G]) -> Option<Vec<AuxiliaryHeads>>,
    ) -> HeadView {
        let root = heads(std::slice::from_ref(game)).and_then(|h| h.into_iter().next());
        let Some(root) = root else {
            return HeadView::default();
        };
        let mut moves = Vec::new();
        game.legal_actions(&mut moves);
        let after: Vec<G> = (moves.iter())
            .map(|&action| {
                let mut next = game.clone();
                next.play(action);
                next
            })
            .collect();
        let mover = f32::from(game.to_move().sign());
        let mut leads = vec![None; game.num_actions()];
        for ((&action, next), h) in moves
            .iter()
            .zip(&after)
            .zip(heads(&after).unwrap_or_default())
        {
            let exact = next.status().is_over().then(|| next.final_score());
            leads[action] = exact.flatten().map(|s| mover * s).or(h.score.map(|s| -s));
        }
        let rows = game.shape().height.max(1);
        let ownership = root.ownership.map(|owners| {
            let width = (owners.len() / rows).max(1);
            owners.chunks(width).rev().flatten().copied().collect()
        });
        HeadView { ownership, leads }
    }
}

fn centiseconds(cs: u64) -> Duration {
    Duration::from_millis(cs.saturating_mul(10))
}

/// A share in [0, 1] as an integer in 1/10000.
fn per_10000(share: f64) -> u32 {
    (share.clamp(0.0, 1.0) * 10_000.0).round() as u32
}

/// An analysis response being written: `=` on the first line, the info lines, the end.
pub struct Stream<'a, W: Write> {
    out: &'a mut W,
    id: Option<String>,
    request: &'a Request,
    heads: HeadView,
    started: bool,
    last: Instant,
    error: Option<io::Error>,
}

impl<'a, W: Write> Stream<'a, W> {
    /// A response to the command with `id`, nothing written yet, showing `heads` with the
    /// search's moves.
    pub fn new(out: &'a mut W, id: Option<&str>, request: &'a Request, heads: HeadView) -> Self {
        Stream {
            out,
            id: id.map(str::to_string),
            request,
            heads,
            started: false,
            last: Instant::now(),
            error: None,
        }
    }

    /// After a search batch: writes the root's moves when the interval has passed.
    pub fn watch<G: Game>(&mut self, search: &Search<G>) {
        if self.last.elapsed() < self.request.interval {
            return;
        }
        self.last = Instant::now();
        let line = self
            .request
            .info_line(search.root(), &search.analysis(), &self.heads);
        if !line.is_empty() {
            self.write_line(&line);
        }
    }

    /// Whether writing failed (the controller is gone).
    pub fn failed(&self) -> bool {
        self.error.is_some()
    }

    fn write_raw(&mut self, text: &str) {
        if self.error.is_none() {
            let written = self.out.write_all(text.as_bytes());
            self.error = written.and_then(|()| self.out.flush()).err();
        }
    }

    /// Writes the response's first line, once.
    fn start(&mut self) {
        if !self.started {
            self.started = true;
            let header = format!("={} \n", self.id.as_deref().unwrap_or(""));
            self.write_raw(&header);
        }
    }

    fn write_line(&mut self, line: &str) {
        self.start();
        self.write_raw(&format!("{line}\n"));
    }

    /// Ends a successful response, with `last` as its final line (`play VERTEX`) if given.
    pub fn finish(mut self, last: Option<&str>) -> io::Result<()> {
        self.start();
        if let Some(line) = last {
            self.write_line(line);
        }
        self.write_raw("\n");
        self.error.map_or(Ok(()), Err)
    }

    /// Ends the response with `message` as a failure, or, once lines are out, as it stands.
    pub fn fail(self, message: &str) -> io::Result<()> {
        if self.started {
            return self.finish(None);
        }
        let id = self.id.as_deref();
        self.out
            .write_all(response(id, false, message).as_bytes())?;
        self.out.flush()
    }
}
