//! Player specs: one string names a player for both `arena` and `play`.
//!
//! ```text
//! random[:OPTS]                      uniformly random legal moves
//! mcts[:OPTS]                        rollout UCT     (sims=1000, c=2, rollouts=1)
//! az:PATH[:OPTS]                     network search  (sims=400, search=puct, batch=8, sym=none;
//!                                    PUCT's c=1.5, fpu=0.25; sims=0: raw policy)
//! solver[:OPTS]                      perfect play (tic-tac-toe, connect-four)
//! td:PATH[:OPTS]                     greedy on a TD(0) value table (`selfplay td0`)
//! gtp:[time=S:]COMMAND LINE          an external GTP engine
//! human                              a person at the terminal
//! OPTS = key=value[,key=value...]    plus time=SECONDS and seed=S where they apply, and
//!                                    resign=W for mcts and az (resign below win rate W for
//!                                    3 moves in a row; off by default)
//! ```
//!
//! Parsing checks only the text (and that an `az` path exists); whether a checkpoint fits the
//! game is checked when the player is built.

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;
use std::time::Duration;

use rzero_engine::network::SymmetryUse;

/// A spec that does not parse; the message is one line naming the spec.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("bad player '{spec}': {problem}")]
pub struct SpecError {
    /// The spec as given.
    pub spec: String,
    /// What is wrong.
    pub problem: SpecProblem,
}

/// What is wrong with a spec.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SpecProblem {
    /// A kind no player has.
    #[error(
        "unknown player '{0}' (expected random, mcts, az:PATH, td:PATH, solver, gtp:COMMAND or \
         human)"
    )]
    UnknownPlayer(String),
    /// `human:...`.
    #[error("human takes no options")]
    HumanOptions,
    /// `az:` or `td:` without a path.
    #[error("missing {what} path ({kind}:PATH)")]
    MissingPath {
        /// The player kind.
        kind: &'static str,
        /// What the path names.
        what: &'static str,
    },
    /// A path that is not there.
    #[error("{what} path {} does not exist", path.display())]
    NoSuchPath {
        /// What the path names.
        what: &'static str,
        /// The path as given.
        path: PathBuf,
    },
    /// `gtp:` without a program.
    #[error("missing command line (gtp:PROGRAM ARGS...)")]
    MissingCommand,
    /// A quote the command line does not close.
    #[error("unclosed {0} in the command line")]
    UnclosedQuote(char),
    /// PUCT's settings on a Gumbel search.
    #[error("c and fpu set PUCT, not search=gumbel")]
    PuctOnGumbel,
    /// An option without `=`.
    #[error("option '{0}' needs a value (key=value)")]
    NoValue(String),
    /// An option the kind does not take.
    #[error("unknown option '{key}' ({kind} takes {takes})")]
    UnknownOption {
        /// The option.
        key: String,
        /// The player kind.
        kind: String,
        /// The options it takes, or `no options`.
        takes: String,
    },
    /// An option given twice.
    #[error("option '{0}' is given twice")]
    Repeated(String),
    /// A value that is none of those the option takes.
    #[error("{key}={value} is not {expected}")]
    BadValue {
        /// The option.
        key: String,
        /// The value as given.
        value: String,
        /// What the option takes.
        expected: &'static str,
    },
    /// A count of zero where at least one is needed.
    #[error("{0} must be at least 1")]
    Zero(String),
}

/// The option `key=value` whose value is not what it takes.
fn bad_value(key: &str, value: &str, expected: &'static str) -> SpecProblem {
    SpecProblem::BadValue {
        key: key.to_string(),
        value: value.to_string(),
        expected,
    }
}

/// The search a network player runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NetSearch {
    /// AlphaZero's PUCT.
    Puct,
    /// Gumbel AlphaZero.
    Gumbel,
}

/// What kind of player, with its own settings.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    /// Uniformly random legal moves.
    Random,
    /// Rollout UCT with the MCTS-solver.
    Mcts {
        /// Simulations per move; `None`: the default, or unlimited under `time=`.
        sims: Option<u32>,
        /// UCT exploration constant.
        c: f32,
        /// Random rollouts per leaf.
        rollouts: usize,
    },
    /// Network-guided search from a checkpoint.
    Az {
        /// A checkpoint directory, or a run directory (its latest checkpoint).
        path: PathBuf,
        /// Simulations per move; `Some(0)` plays the policy head's favourite move.
        sims: Option<u32>,
        /// PUCT or Gumbel.
        search: NetSearch,
        /// Leaves evaluated per network call (virtual loss keeps them apart).
        batch: usize,
        /// PUCT's exploration constant, when not the default.
        c: Option<f32>,
        /// PUCT's first-play-urgency reduction, when not the default.
        fpu: Option<f32>,
        /// The board symmetries the network sees each position under.
        sym: SymmetryUse,
    },
    /// The exact solver.
    Solver,
    /// Greedy play on a TD(0) value table.
    Td {
        /// The table file (`td0.json`), or the TD run directory holding it.
        path: PathBuf,
    },
    /// An external engine speaking GTP on stdin/stdout.
    Gtp {
        /// Program and arguments.
        command: Vec<String>,
    },
    /// A person at the terminal.
    Human,
}

/// A parsed player spec.
#[derive(Clone, Debug, PartialEq)]
pub struct PlayerSpec {
    /// The text it was parsed from (its name in results and tables).
    pub text: String,
    /// The player.
    pub kind: Kind,
    /// Thinking time per move, replacing the simulation count.
    pub time: Option<Duration>,
    /// Base seed of the player's random choices (mixed with the game number).
    pub seed: Option<u64>,
    /// Resigns once its win rate has stayed below this for [`RESIGN_MOVES`] moves in a row
    /// (search players; off unless given).
    pub resign: Option<f32>,
}

/// Own moves in a row below the `resign=` win rate before a player resigns.
pub const RESIGN_MOVES: usize = 3;

/// Default simulations of `mcts`.
pub const MCTS_SIMS: u32 = 1000;
/// Default simulations of `az`.
pub const AZ_SIMS: u32 = 400;
/// Default leaves per network call of `az`: larger batches are faster per simulation, one is
/// the most accurate per simulation.
pub const AZ_BATCH: usize = 8;

/// The simulations a search player runs: as given, else unlimited when timed, else `default`.
pub fn simulations(sims: Option<u32>, time: Option<Duration>, default: u32) -> u32 {
    match (sims, time) {
        (Some(n), _) => n,
        (None, Some(_)) => u32::MAX,
        (None, None) => default,
    }
}

impl fmt::Display for PlayerSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl FromStr for PlayerSpec {
    type Err = SpecError;

    fn from_str(text: &str) -> Result<Self, SpecError> {
        let fail = |problem: SpecProblem| SpecError {
            spec: text.to_string(),
            problem,
        };
        let trimmed = text.trim();
        let (head, rest) = match trimmed.split_once(':') {
            Some((h, r)) => (h, Some(r)),
            None => (trimmed, None),
        };
        let mut spec = PlayerSpec {
            text: trimmed.to_string(),
            kind: Kind::Random,
            time: None,
            seed: None,
            resign: None,
        };
        let options = match head {
            "random" | "solver" | "mcts" => rest.unwrap_or(""),
            "human" if rest.is_none() => "",
            "human" => return Err(fail(SpecProblem::HumanOptions)),
            "az" => return parse_az(spec, rest.unwrap_or("")).map_err(fail),
            "gtp" => return parse_gtp(spec, rest.unwrap_or("")).map_err(fail),
            "td" => return parse_td(spec, rest.unwrap_or("")).map_err(fail),
            other => {
                return Err(fail(SpecProblem::UnknownPlayer(other.to_string())));
            }
        };
        spec.kind = match head {
            "random" => Kind::Random,
            "solver" => Kind::Solver,
            "human" => Kind::Human,
            _ => Kind::Mcts {
                sims: None,
                c: 2.0,
                rollouts: 1,
            },
        };
        apply_options(&mut spec, head, options).map_err(fail)?;
        Ok(spec)
    }
}

/// `KIND:PATH[:OPTS]`: the options are whatever follows the last `:` if it holds an `=`; the
/// path must exist. `what` names the file in messages.
fn path_and_options<'a>(
    kind: &'static str,
    what: &'static str,
    rest: &'a str,
) -> Result<(PathBuf, &'a str), SpecProblem> {
    let (path, options) = match rest.rsplit_once(':') {
        Some((p, o)) if o.contains('=') => (p, o),
        _ => (rest, ""),
    };
    if path.is_empty() {
        return Err(SpecProblem::MissingPath { kind, what });
    }
    let path = PathBuf::from(path);
    if !path.exists() {
        return Err(SpecProblem::NoSuchPath { what, path });
    }
    Ok((path, options))
}

/// `td:PATH[:seed=S]`.
fn parse_td(mut spec: PlayerSpec, rest: &str) -> Result<PlayerSpec, SpecProblem> {
    let (path, options) = path_and_options("td", "table", rest)?;
    spec.kind = Kind::Td { path };
    apply_options(&mut spec, "td", options)?;
    Ok(spec)
}

/// `az:PATH[:OPTS]`.
fn parse_az(mut spec: PlayerSpec, rest: &str) -> Result<PlayerSpec, SpecProblem> {
    let (path, options) = path_and_options("az", "checkpoint", rest)?;
    spec.kind = Kind::Az {
        path,
        sims: None,
        search: NetSearch::Puct,
        batch: AZ_BATCH,
        c: None,
        fpu: None,
        sym: SymmetryUse::Identity,
    };
    apply_options(&mut spec, "az", options)?;
    if let Kind::Az {
        search: NetSearch::Gumbel,
        c,
        fpu,
        ..
    } = &spec.kind
        && (c.is_some() || fpu.is_some())
    {
        return Err(SpecProblem::PuctOnGumbel);
    }
    Ok(spec)
}

/// `gtp:[time=S:]COMMAND`: an options group before the command is recognised by its `key=`
/// items and the absence of blanks.
fn parse_gtp(mut spec: PlayerSpec, rest: &str) -> Result<PlayerSpec, SpecProblem> {
    let (options, command) = match rest.split_once(':') {
        Some((o, c)) if !o.is_empty() && !o.contains(char::is_whitespace) && o.contains('=') => {
            (o, c)
        }
        _ => ("", rest),
    };
    let command = split_command(command)?;
    if command.is_empty() {
        return Err(SpecProblem::MissingCommand);
    }
    spec.kind = Kind::Gtp { command };
    apply_options(&mut spec, "gtp", options)?;
    Ok(spec)
}

/// The keys each kind accepts.
fn allowed(kind: &str) -> &'static [&'static str] {
    match kind {
        "mcts" => &["sims", "c", "rollouts", "time", "seed", "resign"],
        "az" => &[
            "sims", "search", "batch", "c", "fpu", "sym", "time", "seed", "resign",
        ],
        "gtp" => &["time"],
        "td" => &["seed"],
        "human" => &[],
        _ => &["time", "seed"],
    }
}

/// Parses `key=value,...` into `spec`.
fn apply_options(spec: &mut PlayerSpec, kind: &str, options: &str) -> Result<(), SpecProblem> {
    let mut seen: Vec<&str> = Vec::new();
    for item in options.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((key, value)) = item.split_once('=') else {
            return Err(SpecProblem::NoValue(item.to_string()));
        };
        let (key, value) = (key.trim(), value.trim());
        if !allowed(kind).contains(&key) {
            let keys = allowed(kind).join(", ");
            let takes = if keys.is_empty() {
                "no options".into()
            } else {
                keys
            };
            let (key, kind) = (key.to_string(), kind.to_string());
            return Err(SpecProblem::UnknownOption { key, kind, takes });
        }
        if seen.contains(&key) {
            return Err(SpecProblem::Repeated(key.to_string()));
        }
        seen.push(key);
        set_option(spec, key, value)?;
    }
    Ok(())
}

fn set_option(spec: &mut PlayerSpec, key: &str, value: &str) -> Result<(), SpecProblem> {
    match (key, &mut spec.kind) {
        ("time", _) => spec.time = Some(seconds(value)?),
        ("seed", _) => spec.seed = Some(number(key, value)?),
        ("resign", _) => spec.resign = Some(win_rate(key, value)?),
        ("sims", Kind::Mcts { sims, .. }) => *sims = Some(positive(key, value)?),
        ("sims", Kind::Az { sims, .. }) => *sims = Some(number(key, value)?),
        ("c", Kind::Mcts { c, .. }) => *c = non_negative(key, value)?,
        ("rollouts", Kind::Mcts { rollouts, .. }) => *rollouts = positive(key, value)?,
        ("batch", Kind::Az { batch, .. }) => *batch = positive(key, value)?,
        ("c", Kind::Az { c, .. }) => *c = Some(non_negative(key, value)?),
        ("fpu", Kind::Az { fpu, .. }) => *fpu = Some(non_negative(key, value)?),
        ("search", Kind::Az { search, .. }) => {
            *search = match value {
                "puct" => NetSearch::Puct,
                "gumbel" => NetSearch::Gumbel,
                _ => return Err(bad_value(key, value, "puct or gumbel")),
            }
        }
        ("sym", Kind::Az { sym, .. }) => {
            *sym = match value {
                "none" => SymmetryUse::Identity,
                "random" => SymmetryUse::Random,
                "average" => SymmetryUse::Average,
                _ => return Err(bad_value(key, value, "none, random or average")),
            }
        }
        _ => unreachable!("allowed() lists only the keys handled here"),
    }
    Ok(())
}

fn number<T: FromStr>(key: &str, value: &str) -> Result<T, SpecProblem> {
    value
        .parse()
        .map_err(|_| bad_value(key, value, "a whole number"))
}

fn positive<T: FromStr + PartialEq + Default>(key: &str, value: &str) -> Result<T, SpecProblem> {
    let n: T = number(key, value)?;
    if n == T::default() {
        return Err(SpecProblem::Zero(key.to_string()));
    }
    Ok(n)
}

fn non_negative(key: &str, value: &str) -> Result<f32, SpecProblem> {
    match value.parse::<f32>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(bad_value(key, value, "a number >= 0")),
    }
}

/// A win rate strictly between 0 and 1/2.
fn win_rate(key: &str, value: &str) -> Result<f32, SpecProblem> {
    match value.parse::<f32>() {
        Ok(x) if x > 0.0 && x < 0.5 => Ok(x),
        _ => Err(bad_value(key, value, "a win rate between 0 and 0.5")),
    }
}

fn seconds(value: &str) -> Result<Duration, SpecProblem> {
    match value.parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 && s < 1e6 => Ok(Duration::from_secs_f64(s)),
        _ => Err(bad_value("time", value, "a positive number of seconds")),
    }
}

/// Splits a command line into words: blanks separate, single or double quotes group.
pub fn split_command(line: &str) -> Result<Vec<String>, SpecProblem> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut quote: Option<char> = None;
    for ch in line.chars() {
        match (quote, ch) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.get_or_insert_with(String::new).push(c),
            (None, '\'' | '"') => {
                quote = Some(ch);
                word.get_or_insert_with(String::new);
            }
            (None, c) if c.is_whitespace() => words.extend(word.take()),
            (None, c) => word.get_or_insert_with(String::new).push(c),
        }
    }
    if let Some(q) = quote {
        return Err(SpecProblem::UnclosedQuote(q));
    }
    words.extend(word);
    Ok(words)
}

/// Parses several specs, stopping at the first bad one.
pub fn parse_all<S: AsRef<str>>(texts: &[S]) -> Result<Vec<PlayerSpec>, SpecError> {
    texts.iter().map(|t| t.as_ref().parse()).collect()
}
