//! An external GTP engine as a player: a child process fed commands on its stdin, its
//! responses read on a thread so every wait has a deadline.
//!
//! A crash, a refused command or a deadline missed ends the engine's game (the match records why)
//! and the process is restarted for the next game.

use std::io::{BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

use rzero_engine::bot::Decision;
use rzero_engine::contest::{Contestant, Failure, Turn};
use rzero_engine::{Action, Game};

use super::protocol::{Reply, color_name, lossy_lines, parse_reply};
use crate::games::ArenaGame;

/// Deadline of commands other than move generation.
const COMMAND_TIMEOUT: Duration = Duration::from_secs(30);
/// Deadline of a move without a time limit.
const UNTIMED_MOVE_TIMEOUT: Duration = Duration::from_secs(300);
/// Grace beyond a timed move's limit before the engine counts as out of time.
const MOVE_GRACE: Duration = Duration::from_secs(2);
/// KGS's `genmove` of the cleanup phase: the move, or a pass once every dead stone is captured.
const CLEANUP_GENMOVE: &str = "kgs-genmove_cleanup";

/// Why an engine process did not start.
#[derive(Debug, thiserror::Error)]
pub enum SpawnError {
    /// No program named.
    #[error("empty GTP command line")]
    Empty,
    /// The program did not start.
    #[error("cannot start GTP engine {program}: {source}")]
    Start {
        /// The program.
        program: String,
        /// Why.
        source: std::io::Error,
    },
    /// A pipe to it that could not be opened.
    #[error("engine {0} unavailable")]
    Pipe(&'static str),
}

/// A running engine process.
pub struct GtpEngine {
    child: Child,
    stdin: ChildStdin,
    lines: Receiver<String>,
    program: String,
}

impl GtpEngine {
    /// Starts `command` (program and arguments).
    pub fn spawn(command: &[String]) -> Result<GtpEngine, SpawnError> {
        let program = command.first().ok_or(SpawnError::Empty)?.clone();
        let mut child = Command::new(&program)
            .args(&command[1..])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|source| SpawnError::Start {
                program: program.clone(),
                source,
            })?;
        let stdin = child.stdin.take().ok_or(SpawnError::Pipe("stdin"))?;
        let stdout = child.stdout.take().ok_or(SpawnError::Pipe("stdout"))?;
        let (send, lines) = channel();
        std::thread::spawn(move || {
            for line in lossy_lines(BufReader::new(stdout)) {
                let Ok(line) = line else { break };
                if send.send(line.replace('\r', "")).is_err() {
                    break;
                }
            }
        });
        Ok(GtpEngine {
            child,
            stdin,
            lines,
            program,
        })
    }

    /// Sends `command` and waits up to `timeout` for the response.
    pub fn send(&mut self, command: &str, timeout: Duration) -> Result<Reply, Failure> {
        writeln!(self.stdin, "{command}")
            .and_then(|()| self.stdin.flush())
            .map_err(|e| Failure::Crash(format!("{} does not take input: {e}", self.program)))?;
        let deadline = Instant::now() + timeout;
        let mut lines: Vec<String> = Vec::new();
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) if line.trim().is_empty() && !lines.is_empty() => break,
                Ok(line) if line.trim().is_empty() => {}
                Ok(line) => lines.push(line),
                Err(RecvTimeoutError::Timeout) => return Err(Failure::Timeout),
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(Failure::Crash(format!(
                        "{} exited during '{command}'",
                        self.program
                    )));
                }
            }
        }
        parse_reply(&lines).ok_or_else(|| {
            Failure::Crash(format!(
                "{} sent '{}', not a GTP response, to '{command}'",
                self.program, lines[0]
            ))
        })
    }

    /// Sends `command` and fails unless the engine answers with success.
    pub fn expect(&mut self, command: &str, timeout: Duration) -> Result<String, Failure> {
        let reply = self.send(command, timeout)?;
        if reply.ok {
            Ok(reply.text)
        } else {
            Err(Failure::Crash(format!(
                "{} refused '{command}': {}",
                self.program, reply.text
            )))
        }
    }
}

impl Drop for GtpEngine {
    fn drop(&mut self) {
        let _ = self.send("quit", Duration::from_millis(500));
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An external engine taking part in games; restarted after any failure.
pub struct GtpPlayer {
    name: String,
    command: Vec<String>,
    engine: Option<GtpEngine>,
    known: Vec<String>,
    own_time: Option<Duration>,
    time: Option<Duration>,
    /// The time per move the engine was last told, if it was told since it started.
    sent_time: Option<Option<Duration>>,
    /// The move the engine generated itself (ply, action): already on its board.
    own: Option<(usize, Action)>,
    /// Whether it cleans up (`kgs-genmove_cleanup`) for the rest of the game.
    cleaning: bool,
}

impl GtpPlayer {
    /// Starts the engine and checks that it speaks GTP v2.
    pub fn start(name: &str, command: &[String], time: Option<Duration>) -> Result<Self, Failure> {
        let mut player = GtpPlayer {
            name: name.to_string(),
            command: command.to_vec(),
            engine: None,
            known: Vec::new(),
            own_time: time,
            time,
            sent_time: None,
            own: None,
            cleaning: false,
        };
        player.engine()?;
        Ok(player)
    }

    /// The running engine, started (and checked) if it is not running.
    fn engine(&mut self) -> Result<&mut GtpEngine, Failure> {
        if self.engine.is_none() {
            let spawned = GtpEngine::spawn(&self.command);
            let mut engine = spawned.map_err(|e| Failure::Crash(e.to_string()))?;
            let version = engine.expect("protocol_version", COMMAND_TIMEOUT)?;
            if version.trim() != "2" {
                return Err(Failure::Crash(format!(
                    "{} speaks GTP version {version}, not 2",
                    engine.program
                )));
            }
            let commands = engine.expect("list_commands", COMMAND_TIMEOUT)?;
            self.known = commands.lines().map(|l| l.trim().to_string()).collect();
            self.sent_time = None;
            self.engine = Some(engine);
        }
        Ok(self.engine.as_mut().expect("just started"))
    }

    /// Sends a command; any failure stops the engine so the next game restarts it.
    fn expect(&mut self, command: &str, timeout: Duration) -> Result<String, Failure> {
        let result = self.engine()?.expect(command, timeout);
        if result.is_err() {
            self.engine = None;
        }
        result
    }

    fn move_timeout(&self) -> Duration {
        self.time
            .map_or(UNTIMED_MOVE_TIMEOUT, |t| t * 2 + MOVE_GRACE)
    }

    /// Tells the engine the time per move, unless it already knows it.
    fn sync_time(&mut self) -> Result<(), Failure> {
        self.engine()?;
        if self.sent_time == Some(self.time) {
            return Ok(());
        }
        let command = match self.time {
            Some(t) => format!("time_settings 0 {} 1", t.as_secs_f64().ceil().max(1.0)),
            None => "time_settings 0 1 0".into(),
        };
        if self.known.iter().any(|c| c == "time_settings") {
            self.expect(&command, COMMAND_TIMEOUT)?;
        }
        self.sent_time = Some(self.time);
        Ok(())
    }

    /// Asks for a move with `command` (`genmove`, `reg_genmove` or [`CLEANUP_GENMOVE`]) and
    /// parses it.
    fn generate<G: Game>(&mut self, game: &G, command: &str) -> Result<Turn, Failure> {
        self.sync_time()?;
        let command = format!("{command} {}", color_name(game.to_move()));
        let text = self.expect(&command, self.move_timeout())?;
        let vertex = text.trim();
        if vertex.eq_ignore_ascii_case("resign") {
            return Ok(Turn::Resign);
        }
        let action = game
            .parse_action(vertex)
            .map_err(|_| Failure::Illegal(vertex.to_string()))?;
        Ok(Turn::Play(Decision::just(action)))
    }
}

impl<G: ArenaGame> Contestant<G> for GtpPlayer {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn new_game(&mut self, start: &G, _seed: u64) -> Result<(), Failure> {
        self.own = None;
        self.cleaning = false;
        for command in G::gtp_setup(start) {
            self.expect(&command, COMMAND_TIMEOUT)?;
        }
        self.sync_time()
    }

    fn turn(&mut self, game: &G) -> Result<Turn, Failure> {
        let command = if self.cleaning {
            CLEANUP_GENMOVE
        } else {
            "genmove"
        };
        let turn = self.generate(game, command)?;
        if let Turn::Play(d) = &turn {
            self.own = Some((game.ply(), d.action));
        }
        Ok(turn)
    }

    fn observe(&mut self, game: &G, action: Action) -> Result<(), Failure> {
        if self.own.take() == Some((game.ply(), action)) {
            return Ok(());
        }
        let command = format!(
            "play {} {}",
            color_name(game.to_move()),
            game.action_name(action)
        );
        self.expect(&command, COMMAND_TIMEOUT).map(|_| ())
    }

    fn undo(&mut self, plies: usize) -> Result<(), Failure> {
        self.own = None;
        for _ in 0..plies {
            self.expect("undo", COMMAND_TIMEOUT)?;
        }
        Ok(())
    }

    fn hint(&mut self, game: &G) -> Result<Turn, Failure> {
        if self.known.iter().any(|c| c == "reg_genmove") {
            return self.generate(game, "reg_genmove");
        }
        let turn = self.generate(game, "genmove")?;
        if matches!(turn, Turn::Play(_)) {
            self.expect("undo", COMMAND_TIMEOUT)?;
        }
        Ok(turn)
    }

    fn set_move_time(&mut self, time: Option<Duration>) {
        self.time = time.or(self.own_time);
    }

    fn clean_up(&mut self) -> bool {
        self.cleaning = self.known.iter().any(|c| c == CLEANUP_GENMOVE);
        self.cleaning
    }

    /// `final_score`, where the engine knows it (it has seen every move, the last included).
    fn final_count(&mut self, _end: &G) -> Option<String> {
        if !self.known.iter().any(|c| c == "final_score") {
            return None;
        }
        let score = self.expect("final_score", COMMAND_TIMEOUT).ok()?;
        Some(score.trim().to_string())
    }
}
