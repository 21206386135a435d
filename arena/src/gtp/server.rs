//! `play --gtp`: a player behind GTP v2 on a line-based input and output.
//!
//! The server keeps the game (every position, so `undo` is exact) and tells the player each move,
//! so any contestant works behind it, an external engine included. Either colour may move at any
//! time, as GTP allows: in games with a pass, the other side is taken to have passed. Malformed
//! input never stops it (bytes that are not UTF-8 included): every command gets exactly one
//! response, `?` where it cannot be parsed; only `quit` and the end of the input end it.
//!
//! Every command is one entry of one table (`Server::COMMANDS`): its name, whether only Go answers it,
//! and its handler, which the sibling modules write by concern (moves, clock, setup, scoring,
//! search). `list_commands` and `known_command` read the same table.

use std::io::{self, BufRead, Write};

use rzero_engine::search::Search;
use rzero_engine::{Action, Player};

use super::analyze::{Dialect, Request};
use super::clock::Clock;
use super::error::GtpError;
use super::input::Input;
use super::protocol::{Command, parse_command, response};
use crate::games::ArenaGame;
use crate::players::Contestant;

pub use super::scoring::DeadStones;

/// GoGui's analysis menu: `type/label/command`, Go's entries last.
const GOGUI_ANALYZE: [&str; 4] = [
    "string/Show board/showboard",
    "string/Final score/final_score",
    "plist/Dead stones/final_status_list dead",
    "string/Game as SGF/printsgf",
];

/// How the server plays.
#[derive(Clone, Copy, Debug, Default)]
pub struct ServeOptions {
    /// Base seed of the player's games (mixed with the game number).
    pub seed: u64,
    /// Search on the opponent's time: after each move it generates, the player's search goes on
    /// in the position the opponent faces until the next command arrives, and the tree is kept
    /// for the next `genmove` where the opponent's move is in it.
    pub ponder: bool,
    /// How `final_score` and `final_status_list` find the dead stones.
    pub dead_stones: DeadStones,
}

/// The game being played and the player answering `genmove`.
pub(super) struct Server<G: ArenaGame> {
    pub(super) start: G,
    pub(super) positions: Vec<G>,
    /// The moves played, each with whether it is a pass implied by an out-of-turn move.
    pub(super) moves: Vec<(Action, bool)>,
    pub(super) engine: Box<dyn Contestant<G>>,
    pub(super) options: ServeOptions,
    games: u64,
    pub(super) clock: Clock,
    /// Whether the player has just generated a move (and may ponder).
    pub(super) moved: bool,
}

/// What a command handler returns: the response text, or the failure.
pub(super) type Answer = Result<String, GtpError>;

/// What sees a player's search after each batch, and says whether it goes on.
pub(super) type Watch<'a, G> = &'a mut dyn FnMut(&Search<G>) -> bool;

/// A command that answers with one response, from its arguments.
type Respond<G> = fn(&mut Server<G>, &[String]) -> Answer;

/// What answers a command.
enum Handler<G: ArenaGame> {
    /// One response.
    Answer(Respond<G>),
    /// An analysis stream (see [`super::analyze`]) in the dialect, generating a move or not.
    Analyze(Dialect, bool),
}

/// One command of the table.
struct Entry<G: ArenaGame> {
    name: &'static str,
    /// Whether only Go answers it.
    go_only: bool,
    handler: Handler<G>,
}

/// A command every game answers, in the table.
const ANY: bool = false;
/// A command only Go answers, in the table.
const GO: bool = true;

impl<G: ArenaGame> Entry<G> {
    const fn answer(name: &'static str, go_only: bool, handler: Respond<G>) -> Self {
        let handler = Handler::Answer(handler);
        Entry {
            name,
            go_only,
            handler,
        }
    }

    const fn analyze(name: &'static str, dialect: Dialect, genmove: bool) -> Self {
        let handler = Handler::Analyze(dialect, genmove);
        Entry {
            name,
            go_only: false,
            handler,
        }
    }
}

/// The `i`th argument of a command.
fn arg(args: &[String], i: usize) -> Option<&str> {
    args.get(i).map(String::as_str)
}

/// Answers GTP commands from `input` (read on a thread of its own) on `output` until `quit` or
/// the end of the input.
pub fn serve<G: ArenaGame>(
    start: G,
    engine: Box<dyn Contestant<G>>,
    options: ServeOptions,
    input: impl BufRead + Send + 'static,
    mut output: impl Write,
) -> io::Result<()> {
    let mut server = Server {
        positions: vec![start.clone()],
        start,
        moves: Vec::new(),
        engine,
        options,
        games: 0,
        clock: Clock::default(),
        moved: false,
    };
    server.new_game().map_err(io::Error::other)?;
    let mut input = Input::spawn(input);
    while let Some(line) = input.next_line() {
        let Some(command) = parse_command(&line?) else {
            continue;
        };
        server.dispatch(&command, &mut input, &mut output)?;
        if command.name == "quit" {
            break;
        }
        if std::mem::take(&mut server.moved) && server.options.ponder {
            server.ponder(&mut input);
        }
    }
    Ok(())
}

impl<G: ArenaGame> Server<G> {
    /// Every command, in `list_commands` order.
    #[rustfmt::skip]
    const COMMANDS: &'static [Entry<G>] = &[
        Entry::answer("protocol_version", ANY, |_, _| Ok("2".into())),
        Entry::answer("name", ANY, |_, _| Ok("rzero".into())),
        Entry::answer("version", ANY, |_, _| Ok(env!("CARGO_PKG_VERSION").into())),
        Entry::answer("known_command", ANY, |s, a| Ok(s.known(arg(a, 0).unwrap_or("")).to_string())),
        Entry::answer("list_commands", ANY, |s, _| Ok(s.list_commands())),
        Entry::answer("quit", ANY, |_, _| Ok(String::new())),
        Entry::answer("boardsize", ANY, |s, a| s.boardsize(arg(a, 0))),
        Entry::answer("clear_board", ANY, |s, _| s.new_game()),
        Entry::answer("komi", ANY, |s, a| s.komi(arg(a, 0))),
        Entry::answer("play", ANY, |s, a| s.play(arg(a, 0), arg(a, 1))),
        Entry::answer("genmove", ANY, |s, a| s.generate(arg(a, 0), None)),
        Entry::answer("undo", ANY, |s, _| s.undo()),
        Entry::answer("showboard", ANY, |s, _| Ok(format!("\n{}", s.current()))),
        Entry::answer("time_settings", ANY, Self::time_settings),
        Entry::answer("time_left", ANY, Self::time_left),
        Entry::answer("final_score", GO, |s, _| Ok(s.scored_end()?.score)),
        Entry::answer("kgs-time_settings", ANY, Self::kgs_time_settings),
        Entry::answer("gogui-analyze_commands", ANY, |s, _| Ok(s.gogui_analyze_commands())),
        Entry::answer("fixed_handicap", GO, |s, a| s.handicap(arg(a, 0), false)),
        Entry::answer("place_free_handicap", GO, |s, a| s.handicap(arg(a, 0), true)),
        Entry::answer("set_free_handicap", GO, Self::set_free_handicap),
        Entry::answer("printsgf", GO, |s, a| s.printsgf(arg(a, 0))),
        Entry::answer("loadsgf", GO, |s, a| s.loadsgf(arg(a, 0), arg(a, 1))),
        Entry::answer("final_status_list", GO, |s, a| s.final_status_list(arg(a, 0))),
        Entry::analyze("lz-analyze", Dialect::Leela, false),
        Entry::analyze("lz-genmove_analyze", Dialect::Leela, true),
        Entry::analyze("kata-analyze", Dialect::Kata, false),
        Entry::analyze("kata-genmove_analyze", Dialect::Kata, true),
        Entry::analyze("analyze", Dialect::Leela, false),
        Entry::analyze("genmove_analyze", Dialect::Leela, true),
    ];

    pub(super) fn current(&self) -> &G {
        self.positions
            .last()
            .expect("the start position is always there")
    }

    /// The table's entry for `name`, where this game answers it.
    fn entry(&self, name: &str) -> Option<&'static Entry<G>> {
        let go = self.start.go_size().is_some();
        let found = Self::COMMANDS.iter().find(|e| e.name == name);
        found.filter(|e| go || !e.go_only)
    }

    fn known(&self, name: &str) -> bool {
        self.entry(name).is_some()
    }

    fn list_commands(&self) -> String {
        let names: Vec<&str> = (Self::COMMANDS.iter())
            .filter(|e| self.known(e.name))
            .map(|e| e.name)
            .collect();
        names.join("\n")
    }

    /// Answers one command: a response, or an analysis stream written as the search goes.
    fn dispatch(
        &mut self,
        command: &Command,
        input: &mut Input,
        output: &mut impl Write,
    ) -> io::Result<()> {
        let answer = match self.entry(&command.name).map(|e| &e.handler) {
            Some(&Handler::Analyze(dialect, genmove)) => {
                let request = Request::new(dialect, genmove, &command.args);
                return self.analyze(command, request, input, output);
            }
            Some(&Handler::Answer(handler)) => handler(self, &command.args),
            None => Err(GtpError::UnknownCommand),
        };
        let (ok, text) = match answer {
            Ok(text) => (true, text),
            Err(failure) => (false, failure.to_string()),
        };
        output.write_all(response(command.id.as_deref(), ok, &text).as_bytes())?;
        output.flush()
    }

    fn gogui_analyze_commands(&self) -> String {
        let go = self.start.go_size().is_some();
        let entries = if go {
            &GOGUI_ANALYZE[..]
        } else {
            &GOGUI_ANALYZE[..1]
        };
        entries.join("\n")
    }

    /// Clears the board and starts the player on a new game.
    pub(super) fn new_game(&mut self) -> Answer {
        self.positions.truncate(0);
        self.positions.push(self.start.clone());
        self.moves.clear();
        self.games += 1;
        let seed = self.options.seed.wrapping_add(self.games);
        self.engine.new_game(&self.start, seed)?;
        Ok(String::new())
    }
}

/// The player a GTP colour names.
pub(super) fn color(text: Option<&str>) -> Result<Player, GtpError> {
    text.and_then(super::protocol::parse_color)
        .ok_or(GtpError::InvalidColor)
}
