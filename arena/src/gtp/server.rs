//! `play --gtp`: a player behind GTP v2 on a line-based input and output.
//!
//! The server keeps the game (every position, so `undo` is exact) and tells the player each move,
//! so any contestant works behind it, an external engine included. Either colour may move at any
//! time, as GTP allows: in games with a pass, the other side is taken to have passed. Malformed
//! input never stops it (bytes that are not UTF-8 included): every command gets exactly one
//! response, `?` where it cannot be parsed; only `quit` and the end of the input end it.

use std::io::{self, BufRead, Write};
use std::time::Duration;

use rzero_engine::{Action, Player};

use super::protocol::{Command, lossy_lines, parse_color, parse_command, response};
use crate::games::ArenaGame;
use crate::players::{Contestant, Turn};

/// The commands every game answers.
const COMMANDS: [&str; 16] = [
    "protocol_version",
    "name",
    "version",
    "known_command",
    "list_commands",
    "quit",
    "boardsize",
    "clear_board",
    "komi",
    "play",
    "genmove",
    "undo",
    "showboard",
    "time_settings",
    "time_left",
    "final_score",
];

/// Moves assumed left in the main time, to split it into a time per move.
const MOVES_IN_MAIN_TIME: f64 = 30.0;
/// The longest time per move a clock gives (as long as a spec's `time=` may be): any longer
/// would overflow the players' deadlines.
const MAX_MOVE_SECONDS: f64 = 1e6;

/// The clock the controller set: `time_settings` and the latest `time_left` per colour.
#[derive(Clone, Copy, Debug, Default)]
struct Clock {
    /// Main time, byo-yomi time and byo-yomi stones, as set.
    settings: Option<(f64, f64, u32)>,
    /// Time and stones left, per player index.
    left: [Option<(f64, u32)>; 2],
}

impl Clock {
    /// The time to spend on the next move of `player`; `None` for no limit.
    fn per_move(&self, player: Player) -> Option<Duration> {
        let (main, byo, stones) = self.settings?;
        if byo > 0.0 && stones == 0 {
            return None;
        }
        let per_stone = if stones > 0 {
            byo / f64::from(stones)
        } else {
            0.0
        };
        let seconds = match self.left[player.index()] {
            Some((time, s)) if s > 0 => time / f64::from(s),
            Some((time, _)) => time / MOVES_IN_MAIN_TIME + per_stone,
            None => main / MOVES_IN_MAIN_TIME + per_stone,
        };
        // Keep a margin for the protocol round trip. The clock holds finite times only, so
        // `seconds` is not NaN (at worst infinite, which the cap takes).
        Some(Duration::from_secs_f64(
            (seconds * 0.9).clamp(0.05, MAX_MOVE_SECONDS),
        ))
    }
}

/// The game being played and the player answering `genmove`.
struct Server<G: ArenaGame> {
    start: G,
    positions: Vec<G>,
    /// The moves played, each with whether it is a pass implied by an out-of-turn move.
    moves: Vec<(Action, bool)>,
    engine: Box<dyn Contestant<G>>,
    seed: u64,
    games: u64,
    clock: Clock,
}

/// What a command handler returns: the response text, or the failure message.
type Answer = Result<String, String>;

/// Answers GTP commands from `input` on `output` until `quit` or the end of the input.
pub fn serve<G: ArenaGame>(
    start: G,
    engine: Box<dyn Contestant<G>>,
    seed: u64,
    input: impl BufRead,
    mut output: impl Write,
) -> io::Result<()> {
    let mut server = Server {
        positions: vec![start.clone()],
        start,
        moves: Vec::new(),
        engine,
        seed,
        games: 0,
        clock: Clock::default(),
    };
    server.new_game().map_err(io::Error::other)?;
    for line in lossy_lines(input) {
        let Some(command) = parse_command(&line?) else {
            continue;
        };
        let answer = server.handle(&command);
        let (ok, text) = match &answer {
            Ok(text) => (true, text.as_str()),
            Err(text) => (false, text.as_str()),
        };
        output.write_all(response(command.id.as_deref(), ok, text).as_bytes())?;
        output.flush()?;
        if command.name == "quit" {
            break;
        }
    }
    Ok(())
}

impl<G: ArenaGame> Server<G> {
    fn current(&self) -> &G {
        self.positions
            .last()
            .expect("the start position is always there")
    }

    fn known(&self, name: &str) -> bool {
        COMMANDS.contains(&name) && (name != "final_score" || self.start.final_score().is_some())
    }

    fn handle(&mut self, c: &Command) -> Answer {
        if !self.known(&c.name) {
            return Err("unknown command".into());
        }
        let arg = |i: usize| c.args.get(i).map(String::as_str);
        match c.name.as_str() {
            "protocol_version" => Ok("2".into()),
            "name" => Ok("rzero".into()),
            "version" => Ok(env!("CARGO_PKG_VERSION").into()),
            "known_command" => Ok(self.known(arg(0).unwrap_or("")).to_string()),
            "list_commands" => Ok(self.list_commands()),
            "quit" => Ok(String::new()),
            "boardsize" => self.boardsize(arg(0)),
            "clear_board" => self.new_game(),
            "komi" => self.komi(arg(0)),
            "play" => self.play(arg(0), arg(1)),
            "genmove" => self.genmove(arg(0)),
            "undo" => self.undo(),
            "showboard" => Ok(format!("\n{}", self.current())),
            "final_score" => Ok(self.current().final_score().unwrap_or_default()),
            "time_settings" => self.time_settings(&c.args),
            _ => self.time_left(&c.args),
        }
    }

    fn list_commands(&self) -> String {
        let names: Vec<&str> = COMMANDS.into_iter().filter(|n| self.known(n)).collect();
        names.join("\n")
    }

    /// Clears the board and starts the player on a new game.
    fn new_game(&mut self) -> Answer {
        self.positions.truncate(0);
        self.positions.push(self.start.clone());
        self.moves.clear();
        self.games += 1;
        let seed = self.seed.wrapping_add(self.games);
        self.engine
            .new_game(&self.start, seed)
            .map_err(|e| format!("engine failed: {e}"))?;
        Ok(String::new())
    }

    /// Changes the board size, unless the game or the player cannot take it.
    fn boardsize(&mut self, size: Option<&str>) -> Answer {
        let size: usize = size
            .and_then(|s| s.parse().ok())
            .ok_or("boardsize not an integer")?;
        let start = G::resized(&self.start, size).map_err(|_| "unacceptable size")?;
        let old = std::mem::replace(&mut self.start, start);
        if self.new_game().is_err() {
            self.start = old;
            self.new_game()?;
            return Err("unacceptable size".into());
        }
        Ok(String::new())
    }

    /// Sets komi (for games that have it) and replays the moves so far under it.
    fn komi(&mut self, komi: Option<&str>) -> Answer {
        let komi: f32 = komi
            .and_then(|k| k.parse().ok())
            .filter(|k: &f32| k.is_finite())
            .ok_or("komi not a float")?;
        let Some(start) = G::with_komi(&self.start, komi) else {
            return Ok(String::new());
        };
        self.start = start;
        let moves = std::mem::take(&mut self.moves);
        self.new_game()?;
        for (action, implied) in moves {
            self.apply(action, implied)?;
        }
        Ok(String::new())
    }

    /// The pass, and the position after it, that lets `player` move now. GTP lets a controller
    /// play either colour at any time (handicap stones, set-up positions); that reads as a pass by
    /// the side to move, in games that have one. `None` when `player` is to move or the game is
    /// over; an error where no pass can make it `player`'s turn without ending the game.
    fn pass_for(&self, player: Player) -> Result<Option<(Action, G)>, String> {
        let game = self.current();
        if player == game.to_move() || game.status().is_over() {
            return Ok(None);
        }
        let pass = game.parse_action("pass").ok().filter(|&a| game.is_legal(a));
        let pass = pass.ok_or("illegal move")?;
        let mut after = game.clone();
        after.play(pass);
        if after.status().is_over() {
            return Err("illegal move".into());
        }
        Ok(Some((pass, after)))
    }

    fn play(&mut self, color: Option<&str>, vertex: Option<&str>) -> Answer {
        let player = color.and_then(parse_color).ok_or("invalid color")?;
        let pass = self.pass_for(player)?;
        let game = pass.as_ref().map_or(self.current(), |(_, after)| after);
        let vertex = vertex.ok_or("invalid coordinate")?;
        let action = game
            .parse_action(vertex)
            .map_err(|_| "invalid coordinate")?;
        if !game.is_legal(action) {
            return Err("illegal move".into());
        }
        if let Some((pass, _)) = pass {
            self.apply(pass, true)?;
        }
        self.apply(action, false)?;
        Ok(String::new())
    }

    /// Plays a legal action (`implied`: a pass made for an out-of-turn move) and tells the player.
    fn apply(&mut self, action: Action, implied: bool) -> Result<(), String> {
        let mut next = self.current().clone();
        self.engine
            .observe(&next, action)
            .map_err(|e| format!("engine failed: {e}"))?;
        next.play(action);
        self.positions.push(next);
        self.moves.push((action, implied));
        Ok(())
    }

    fn genmove(&mut self, color: Option<&str>) -> Answer {
        let player = color.and_then(parse_color).ok_or("invalid color")?;
        if let Some((pass, _)) = self.pass_for(player)? {
            self.apply(pass, true)?;
        }
        let game = self.current().clone();
        if game.status().is_over() {
            return match game.final_score() {
                Some(_) => Ok("pass".into()),
                None => Err("the game is over".into()),
            };
        }
        self.engine.set_move_time(self.clock.per_move(player));
        let turn = self
            .engine
            .turn(&game)
            .map_err(|e| format!("engine failed: {e}"))?;
        let Turn::Play(decision) = turn else {
            return Ok("resign".into());
        };
        if !game.is_legal(decision.action) {
            return Err("engine failed: it chose an illegal move".into());
        }
        self.apply(decision.action, false)?;
        Ok(game.action_name(decision.action))
    }

    fn undo(&mut self) -> Answer {
        if self.moves.is_empty() {
            return Err("cannot undo".into());
        }
        self.moves.pop();
        // A pass implied by an out-of-turn move goes with that move.
        let count = if self.moves.pop_if(|(_, implied)| *implied).is_some() {
            2
        } else {
            1
        };
        self.positions.truncate(self.positions.len() - count);
        self.engine
            .undo(count)
            .map_err(|e| format!("engine failed: {e}"))?;
        Ok(String::new())
    }

    fn time_settings(&mut self, args: &[String]) -> Answer {
        let [main, byo, stones] = args else {
            return Err("syntax error".into());
        };
        let (Some(main), Some(byo), Ok(stones)) = (seconds(main), seconds(byo), stones.parse())
        else {
            return Err("syntax error".into());
        };
        if main < 0.0 || byo < 0.0 {
            return Err("syntax error".into());
        }
        self.clock = Clock {
            settings: Some((main, byo, stones)),
            left: [None; 2],
        };
        Ok(String::new())
    }

    fn time_left(&mut self, args: &[String]) -> Answer {
        let [color, time, stones] = args else {
            return Err("syntax error".into());
        };
        let player = parse_color(color).ok_or("invalid color")?;
        let time = seconds(time).ok_or("syntax error")?;
        let stones: u32 = stones.parse().map_err(|_| "syntax error")?;
        self.clock.left[player.index()] = Some((time.max(0.0), stones));
        Ok(String::new())
    }
}

/// A clock's number of seconds: finite (`inf` and `NaN` parse as floats but are no time).
fn seconds(text: &str) -> Option<f64> {
    text.parse().ok().filter(|s: &f64| s.is_finite())
}
