//! `play --gtp`: a player behind GTP v2 on a line-based input and output.
//!
//! The server keeps the game (every position, so `undo` is exact) and tells the player each move,
//! so any contestant works behind it, an external engine included. Either colour may move at any
//! time, as GTP allows: in games with a pass, the other side is taken to have passed. Malformed
//! input never stops it (bytes that are not UTF-8 included): every command gets exactly one
//! response, `?` where it cannot be parsed; only `quit` and the end of the input end it.

use std::io::{self, BufRead, Write};
use std::path::Path;
use std::time::Duration;

use rzero_engine::search::Search;
use rzero_engine::{Action, Player};

use super::analyze::{ANALYZE_COMMANDS, HeadView, MAX_ANALYSIS_NODES, Request, Stream};
use super::handicap;
use super::input::Input;
use super::protocol::{Command, color_name, parse_color, parse_command, response};
use crate::formats::sgf_read::{GoRecord, read_go};
use crate::games::{ArenaGame, ScoredEnd};
use crate::players::{Contestant, Turn};

/// The commands every game answers (those of [`GO_COMMANDS`] Go only).
const COMMANDS: [&str; 24] = [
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
    "kgs-time_settings",
    "gogui-analyze_commands",
    "fixed_handicap",
    "place_free_handicap",
    "set_free_handicap",
    "printsgf",
    "loadsgf",
    "final_status_list",
];

/// The commands only Go answers.
const GO_COMMANDS: [&str; 7] = [
    "final_score",
    "final_status_list",
    "fixed_handicap",
    "place_free_handicap",
    "set_free_handicap",
    "printsgf",
    "loadsgf",
];

/// GoGui's analysis menu: `type/label/command`, Go's entries last.
const GOGUI_ANALYZE: [&str; 4] = [
    "string/Show board/showboard",
    "string/Final score/final_score",
    "plist/Dead stones/final_status_list dead",
    "string/Game as SGF/printsgf",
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

/// Where the owners that judge dead stones come from (GTP `final_score`, `final_status_list`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum DeadStones {
    /// Random playouts from the position (see `rzero_games::go::FinalStatus`).
    #[default]
    Playouts,
    /// The player's ownership head, where its network has one (playouts otherwise).
    Ownership,
}

/// The game being played and the player answering `genmove`.
struct Server<G: ArenaGame> {
    start: G,
    positions: Vec<G>,
    /// The moves played, each with whether it is a pass implied by an out-of-turn move.
    moves: Vec<(Action, bool)>,
    engine: Box<dyn Contestant<G>>,
    options: ServeOptions,
    games: u64,
    clock: Clock,
    /// Whether the player has just generated a move (and may ponder).
    moved: bool,
}

/// What a command handler returns: the response text, or the failure message.
type Answer = Result<String, String>;

/// What sees a player's search after each batch, and says whether it goes on.
type Watch<'a, G> = &'a mut dyn FnMut(&Search<G>) -> bool;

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
        if let Some(request) = Request::parse(&command.name, &command.args) {
            server.analyze(&command, request, &mut input, &mut output)?;
        } else {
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
        if std::mem::take(&mut server.moved) && server.options.ponder {
            server.ponder(&mut input);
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
        let ours = COMMANDS.contains(&name) || ANALYZE_COMMANDS.contains(&name);
        ours && (!GO_COMMANDS.contains(&name) || self.start.go_size().is_some())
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
            "final_score" => Ok(self.scored_end()?.score),
            "final_status_list" => self.final_status_list(arg(0)),
            "time_settings" => self.time_settings(&c.args),
            "time_left" => self.time_left(&c.args),
            "kgs-time_settings" => self.kgs_time_settings(&c.args),
            "gogui-analyze_commands" => Ok(self.gogui_analyze_commands()),
            "fixed_handicap" => self.handicap(arg(0), false),
            "place_free_handicap" => self.handicap(arg(0), true),
            "set_free_handicap" => self.set_free_handicap(&c.args),
            "loadsgf" => self.loadsgf(arg(0), arg(1)),
            _ => self.printsgf(arg(0)),
        }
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

    fn list_commands(&self) -> String {
        let all = COMMANDS.into_iter().chain(ANALYZE_COMMANDS);
        let names: Vec<&str> = all.filter(|n| self.known(n)).collect();
        names.join("\n")
    }

    /// Clears the board and starts the player on a new game.
    fn new_game(&mut self) -> Answer {
        self.positions.truncate(0);
        self.positions.push(self.start.clone());
        self.moves.clear();
        self.games += 1;
        let seed = self.options.seed.wrapping_add(self.games);
        self.engine
            .new_game(&self.start, seed)
            .map_err(|e| format!("engine failed: {e}"))?;
        Ok(String::new())
    }

    fn boardsize(&mut self, size: Option<&str>) -> Answer {
        let size: usize = size
            .and_then(|s| s.parse().ok())
            .ok_or("boardsize not an integer")?;
        self.set_size(size)
    }

    /// Changes the board size and clears the board, unless the game or the player cannot take
    /// the size.
    fn set_size(&mut self, size: usize) -> Answer {
        let start = G::resized(&self.start, size).map_err(|_| "unacceptable size")?;
        let old = std::mem::replace(&mut self.start, start);
        if self.new_game().is_err() {
            self.start = old;
            self.new_game()?;
            return Err("unacceptable size".into());
        }
        Ok(String::new())
    }

    fn komi(&mut self, komi: Option<&str>) -> Answer {
        let komi: f32 = komi
            .and_then(|k| k.parse().ok())
            .filter(|k: &f32| k.is_finite())
            .ok_or("komi not a float")?;
        self.set_komi(komi)
    }

    /// Sets komi (for games that have it) and replays the moves so far under it.
    fn set_komi(&mut self, komi: f32) -> Answer {
        let Some(start) = G::with_komi(&self.start, komi) else {
            return Ok(String::new());
        };
        let moves = std::mem::take(&mut self.moves);
        self.replay(start, moves)
    }

    /// Starts the game over from `start` and plays `moves` (each with whether it is an implied
    /// pass) again, telling the player.
    fn replay(&mut self, start: G, moves: Vec<(Action, bool)>) -> Answer {
        self.start = start;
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
        self.generate(color, None)
    }

    /// `genmove`, with the player's search watched by `watch` where it has one.
    fn generate(&mut self, color: Option<&str>, watch: Option<Watch<'_, G>>) -> Answer {
        let player = color.and_then(parse_color).ok_or("invalid color")?;
        if let Some((pass, _)) = self.pass_for(player)? {
            self.apply(pass, true)?;
        }
        let game = self.current().clone();
        if game.status().is_over() {
            return match game.rules_score() {
                Some(_) => Ok("pass".into()),
                None => Err("the game is over".into()),
            };
        }
        self.engine.set_move_time(self.clock.per_move(player));
        let watched = watch.and_then(|w| self.engine.turn_watched(&game, w));
        let turn = watched
            .unwrap_or_else(|| self.engine.turn(&game))
            .map_err(|e| format!("engine failed: {e}"))?;
        let Turn::Play(decision) = turn else {
            return Ok("resign".into());
        };
        if !game.is_legal(decision.action) {
            return Err("engine failed: it chose an illegal move".into());
        }
        self.apply(decision.action, false)?;
        self.moved = true;
        Ok(game.action_name(decision.action))
    }

    /// Answers an analysis command (see [`super::analyze`]), writing as the search goes: the
    /// `genmove` forms until the move's budget is spent, the others until the next line of input
    /// arrives (or the search can grow no further).
    fn analyze(
        &mut self,
        command: &Command,
        request: Result<Request, String>,
        input: &mut Input,
        out: &mut impl Write,
    ) -> io::Result<()> {
        let id = command.id.as_deref();
        let request = match request {
            Ok(request) => request,
            Err(message) => {
                out.write_all(response(id, false, &message).as_bytes())?;
                return out.flush();
            }
        };
        let heads = match self.analysed(request.player) {
            Ok(game) => HeadView::of(&game, |positions| self.engine.heads(positions)),
            Err(_) => HeadView::default(),
        };
        let mut stream = Stream::new(out, id, &request, heads);
        if request.genmove {
            let color = request.player.map(color_name);
            let mut watch = |search: &Search<G>| {
                stream.watch(search);
                !stream.failed()
            };
            return match self.generate(color, Some(&mut watch)) {
                Ok(vertex) => stream.finish(Some(&format!("play {vertex}"))),
                Err(message) => stream.fail(&message),
            };
        }
        let game = match self.analysed(request.player) {
            Ok(game) => game,
            Err(message) => return stream.fail(&message),
        };
        let searched = self.search_until_input(&game, input, &mut |search| {
            stream.watch(search);
            !stream.failed()
        });
        match searched {
            Ok(()) => stream.finish(None),
            Err(message) => stream.fail(&message),
        }
    }

    /// Searches the position the opponent now faces until the next command arrives, so the
    /// next `genmove` finds the tree grown. A player without a search does not ponder; one
    /// that fails here fails again at its next move, where it is reported.
    fn ponder(&mut self, input: &mut Input) {
        let game = self.current().clone();
        if !game.status().is_over() {
            let _ = self.search_until_input(&game, input, &mut |_| true);
        }
    }

    /// Searches `game` (each of the player's budgets in turn, reusing the tree) until a line of
    /// input arrives or `watch`, which sees the tree after each batch, says stop. Where the
    /// search can grow no further (a proven root, [`MAX_ANALYSIS_NODES`]) it waits for the line.
    fn search_until_input(
        &mut self,
        game: &G,
        input: &mut Input,
        watch: Watch<'_, G>,
    ) -> Result<(), String> {
        loop {
            let (mut batches, mut full, mut stop) = (0u64, false, false);
            let searched = self.engine.search_watched(game, &mut |search| {
                batches += 1;
                full = search.tree_size() >= MAX_ANALYSIS_NODES;
                stop = !watch(search);
                !(full || stop || input.arrived())
            });
            match searched {
                None => return Err("the player has no search to analyse".into()),
                Some(Err(e)) => return Err(format!("engine failed: {e}")),
                Some(Ok(())) => {}
            }
            if stop || input.arrived() {
                return Ok(());
            }
            if full || batches == 0 {
                input.wait();
                return Ok(());
            }
        }
    }

    /// The position to analyse for `player` (after a pass where the other side is to move).
    fn analysed(&self, player: Option<Player>) -> Result<G, String> {
        let pass = player.map(|p| self.pass_for(p)).transpose()?.flatten();
        let game = pass.map_or_else(|| self.current().clone(), |(_, after)| after);
        if game.status().is_over() {
            return Err("the game is over".into());
        }
        Ok(game)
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

    /// KGS's time systems onto the clock: `none`, `absolute MAIN`, `byoyomi MAIN PERIOD
    /// PERIODS` (a period a move, so as Canadian with one stone) and `canadian MAIN BYO STONES`.
    fn kgs_time_settings(&mut self, args: &[String]) -> Answer {
        let Some((system, numbers)) = args.split_first() else {
            return Err("syntax error".into());
        };
        fn settings(main: &str, byo: &str, stones: &str) -> [String; 3] {
            [main, byo, stones].map(str::to_string)
        }
        match (system.to_ascii_lowercase().as_str(), numbers) {
            ("none", []) => {
                self.clock = Clock::default();
                Ok(String::new())
            }
            ("absolute", [main]) => self.time_settings(&settings(main, "0", "0")),
            ("byoyomi", [main, period, periods]) if periods.parse::<u32>().is_ok() => {
                self.time_settings(&settings(main, period, "1"))
            }
            ("canadian", [main, byo, stones]) => self.time_settings(&settings(main, byo, stones)),
            _ => Err("syntax error".into()),
        }
    }

    /// `fixed_handicap N` (the specification's layout) and `place_free_handicap N` (the same
    /// points: the engine may place fewer than asked, at most the layout's maximum): black
    /// stones on the empty board, white then to move.
    fn handicap(&mut self, stones: Option<&str>, free: bool) -> Answer {
        let size = self.start.go_size().ok_or("unknown command")?;
        let stones: usize = stones
            .and_then(|s| s.parse().ok())
            .ok_or("invalid number of stones")?;
        if !self.moves.is_empty() {
            return Err("board not empty".into());
        }
        let placed = if free {
            stones.min(handicap::max_fixed(size))
        } else {
            stones
        };
        let vertices = handicap::fixed_points(size, placed)?;
        self.place_handicap(&vertices)?;
        Ok(vertices.join(" "))
    }

    /// `set_free_handicap V...`: black stones where the controller says, on the empty board.
    fn set_free_handicap(&mut self, vertices: &[String]) -> Answer {
        if !self.moves.is_empty() {
            return Err("board not empty".into());
        }
        if vertices.len() < 2 {
            return Err("invalid number of stones".into());
        }
        self.place_handicap(vertices)?;
        Ok(String::new())
    }

    /// Plays `vertices` for black (white passing between them); all or none.
    fn place_handicap(&mut self, vertices: &[String]) -> Result<(), String> {
        for vertex in vertices {
            if let Err(message) = self.play(Some("b"), Some(vertex.as_str())) {
                while !self.moves.is_empty() {
                    self.undo()?;
                }
                return Err(format!("{message}: {vertex}"));
            }
        }
        Ok(())
    }

    /// `printsgf [FILE]`: the game so far as SGF, as the response or into `FILE` (written whole
    /// or not at all).
    fn printsgf(&mut self, file: Option<&str>) -> Answer {
        let game = self.current().clone();
        let moves: Vec<String> = (self.positions.iter().zip(&self.moves))
            .map(|(position, &(action, _))| position.action_name(action))
            .collect();
        let result = if game.status().is_over() {
            self.scored_end()?.score
        } else {
            "?".into()
        };
        let sgf = self
            .start
            .moves_sgf(&moves, &result)
            .ok_or("unknown command")?;
        let sgf = sgf.map_err(|e| e.to_string())?;
        let Some(file) = file else {
            return Ok(sgf);
        };
        let text = format!("{sgf}\n");
        rzero_engine::atomic::write(Path::new(file), text.as_bytes())
            .map_err(|e| format!("cannot write {file}: {e}"))?;
        Ok(String::new())
    }

    /// `loadsgf FILE [MOVE]`: the game of an SGF record, its board size and komi, setup stones
    /// and moves, up to the position before move `MOVE` (1-based, as GTP counts) or to its end.
    /// All or nothing: where the file cannot be read or played, the game stays as it was.
    fn loadsgf(&mut self, file: Option<&str>, number: Option<&str>) -> Answer {
        let file = file.ok_or("missing file name")?;
        let number = match number {
            Some(n) => n.parse().map_err(|_| "move number not an integer")?,
            None => usize::MAX,
        };
        let text = std::fs::read_to_string(file).map_err(|_| "cannot load file")?;
        let record = read_go(&text).map_err(|e| format!("cannot load file: {e}"))?;
        let (start, moves) = (self.start.clone(), self.moves.clone());
        let loaded = self.load(&record, number);
        if loaded.is_err() {
            self.replay(start, moves)?;
        }
        loaded
    }

    /// Sets the board up as `record` has it before move `number` (see [`Server::loadsgf`]).
    fn load(&mut self, record: &GoRecord, number: usize) -> Answer {
        self.set_size(record.size)?;
        if let Some(komi) = record.komi {
            self.set_komi(komi as f32)?;
        }
        for stone in record.before_move(number) {
            let colour = color_name(stone.player);
            self.play(Some(colour), Some(&stone.vertex))
                .map_err(|e| format!("illegal move in file: {colour} {} ({e})", stone.vertex))?;
        }
        Ok(String::new())
    }

    /// The position's score and stone statuses as players count them: the dead judged by Monte
    /// Carlo ownership seeded by the server's seed, or by the player's ownership head under
    /// [`DeadStones::Ownership`] (asking again gives the same answer either way).
    fn scored_end(&mut self) -> Result<ScoredEnd, String> {
        let game = self.current().clone();
        let scored = game.scored_end(self.options.seed, self.first_player_owners(&game));
        scored.ok_or_else(|| "unknown command".into())
    }

    /// The player's ownership head on `game`, each cell's owner for the first player, where
    /// the server judges dead stones by it.
    fn first_player_owners(&mut self, game: &G) -> Option<Vec<f32>> {
        if self.options.dead_stones != DeadStones::Ownership {
            return None;
        }
        let heads = self.engine.heads(std::slice::from_ref(game))?;
        let owners = heads.into_iter().next()?.ownership?;
        let sign = f32::from(game.to_move().sign());
        Some(owners.into_iter().map(|o| sign * o).collect())
    }

    /// `final_status_list dead|alive|seki`: the stones of that status, on one line.
    fn final_status_list(&mut self, status: Option<&str>) -> Answer {
        let scored = self.scored_end()?;
        let stones = match status.map(str::to_ascii_lowercase).as_deref() {
            Some("dead") => scored.dead,
            Some("alive") => scored.alive,
            Some("seki") => scored.seki,
            _ => return Err("syntax error".into()),
        };
        Ok(stones.join(" "))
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
