//! `play`: a person against the engine, one line of input at a time.
//!
//! After every move the board is shown; after the engine's, its move, its evaluation (win
//! probability `(v + 1) / 2` for the engine) and its top moves with their shares. Commands:
//! `undo`, `hint`, `new`, `swap`, `help`, `quit`; anything else is read as a move. A bad line
//! gets one line of explanation and the prompt again. The end of the input ends the game.

use std::io::{self, BufRead, Write};

use rzero_engine::bot::Decision;
use rzero_engine::{Action, Game, Player, Status, parse_legal};

use crate::games::ArenaGame;
use crate::gtp::protocol::lossy_lines;
use crate::players::{Contestant, Turn};

const HELP: &str = "moves in the game's notation; commands: undo (take back your last move \
                    and the reply), hint, new (new game), swap (change sides), help, quit";

/// How the terminal game talks.
#[derive(Clone, Copy, Debug)]
pub struct TerminalOptions {
    /// The side the person plays.
    pub human: Player,
    /// Print each input line after the prompt (for transcripts when the input is a pipe).
    pub echo: bool,
    /// Base seed of the engine's games.
    pub seed: u64,
}

/// The terminal game's state: every position of the current game, so undo is exact.
struct TerminalGame<'a, G: ArenaGame, W> {
    start: G,
    positions: Vec<G>,
    engine: &'a mut dyn Contestant<G>,
    options: TerminalOptions,
    games: u64,
    resigned: Option<Player>,
    out: W,
}

/// Plays in the terminal from `start` until `quit` or the end of `input`.
pub fn play_in_terminal<G: ArenaGame>(
    start: G,
    engine: &mut dyn Contestant<G>,
    options: TerminalOptions,
    input: impl BufRead,
    out: impl Write,
) -> io::Result<()> {
    let mut terminal = TerminalGame {
        positions: vec![start.clone()],
        start,
        engine,
        options,
        games: 0,
        resigned: None,
        out,
    };
    writeln!(terminal.out, "{HELP}")?;
    terminal.new_game()?;
    let mut lines = lossy_lines(input);
    loop {
        if terminal.engine_to_move() {
            if !terminal.engine_moves()? {
                return Ok(());
            }
            continue;
        }
        write!(terminal.out, "{}> ", terminal.prompt())?;
        terminal.out.flush()?;
        let Some(line) = lines.next() else {
            writeln!(terminal.out)?;
            return Ok(());
        };
        let line = line?;
        if terminal.options.echo {
            writeln!(terminal.out, "{line}")?;
        }
        if !terminal.command(line.trim())? {
            return Ok(());
        }
    }
}

impl<G: ArenaGame, W: Write> TerminalGame<'_, G, W> {
    fn current(&self) -> &G {
        self.positions
            .last()
            .expect("the start position is always there")
    }

    fn is_over(&self) -> bool {
        self.resigned.is_some() || self.current().status().is_over()
    }

    fn engine_to_move(&self) -> bool {
        !self.is_over() && self.current().to_move() != self.options.human
    }

    fn prompt(&self) -> &'static str {
        if self.is_over() {
            "game over (new, undo, swap, quit)"
        } else {
            "your move"
        }
    }

    /// Handles one input line; false to end the game.
    fn command(&mut self, line: &str) -> io::Result<bool> {
        match line {
            "" => {}
            "quit" | "exit" => return Ok(false),
            "help" => writeln!(self.out, "{HELP}")?,
            "new" => self.new_game()?,
            "undo" => self.undo()?,
            "hint" => self.hint()?,
            "swap" => {
                self.options.human = self.options.human.other();
                writeln!(self.out, "you now play {}", side(self.options.human))?;
            }
            text => self.human_move(text)?,
        }
        Ok(true)
    }

    fn new_game(&mut self) -> io::Result<()> {
        self.positions.truncate(1);
        self.positions[0] = self.start.clone();
        self.resigned = None;
        self.games += 1;
        let seed = self.options.seed.wrapping_add(self.games);
        if let Err(e) = self.engine.new_game(&self.start, seed) {
            writeln!(self.out, "engine failed: {e}")?;
        }
        writeln!(self.out, "new game: you play {}", side(self.options.human))?;
        self.show()
    }

    fn show(&mut self) -> io::Result<()> {
        let board = self.current().to_string();
        writeln!(self.out, "{}", board.trim_end())?;
        if let Some(text) = self.result() {
            writeln!(self.out, "{text}")?;
        }
        Ok(())
    }

    /// The end of the game, told from the person's side.
    fn result(&self) -> Option<String> {
        let status = match self.resigned {
            Some(p) => Status::Won(p.other()),
            None => self.current().status(),
        };
        let score = self
            .current()
            .rules_score()
            .map(|s| format!(" ({s})"))
            .unwrap_or_default();
        let text = match status.value_for(self.options.human)? {
            v if v > 0.0 => "you win",
            v if v < 0.0 => "you lose",
            _ => "draw",
        };
        Some(format!("game over: {text}{score}"))
    }

    fn human_move(&mut self, text: &str) -> io::Result<()> {
        if self.is_over() {
            return writeln!(self.out, "the game is over: type new, undo or quit");
        }
        match parse_legal(self.current(), text) {
            Ok(action) => self.apply(action),
            Err(e) => writeln!(self.out, "{e} (type help for commands)"),
        }
    }

    /// Plays `action`, tells the engine, shows the board.
    fn apply(&mut self, action: Action) -> io::Result<()> {
        let mut next = self.current().clone();
        if let Err(e) = self.engine.observe(&next, action) {
            writeln!(self.out, "engine failed: {e}")?;
        }
        next.play(action);
        self.positions.push(next);
        self.show()
    }

    /// The engine's move; false if it failed (play ends).
    fn engine_moves(&mut self) -> io::Result<bool> {
        let game = self.current().clone();
        let me = mark(game.to_move());
        match self.engine.turn(&game) {
            Err(e) => {
                writeln!(self.out, "engine failed: {e}")?;
                Ok(false)
            }
            Ok(Turn::Resign) => {
                self.resigned = Some(game.to_move());
                writeln!(self.out, "rzero ({me}) resigns")?;
                self.show()?;
                Ok(true)
            }
            Ok(Turn::Play(d)) if !game.is_legal(d.action) => {
                writeln!(self.out, "engine failed: it chose an illegal move")?;
                Ok(false)
            }
            Ok(Turn::Play(d)) => {
                writeln!(
                    self.out,
                    "rzero ({me}) plays {}",
                    game.action_name(d.action)
                )?;
                writeln!(self.out, "{}", describe(&game, &d, "rzero"))?;
                self.apply(d.action)?;
                Ok(true)
            }
        }
    }

    fn hint(&mut self) -> io::Result<()> {
        if self.is_over() {
            return writeln!(self.out, "the game is over: no hint");
        }
        let game = self.current().clone();
        match self.engine.hint(&game) {
            Ok(Turn::Play(d)) => {
                let name = game.action_name(d.action);
                writeln!(self.out, "hint: {name}; {}", describe(&game, &d, "you"))
            }
            Ok(Turn::Resign) => writeln!(self.out, "hint: the engine would resign here"),
            Err(e) => writeln!(self.out, "engine failed: {e}"),
        }
    }

    /// Takes back the person's last move and every engine move after it.
    fn undo(&mut self) -> io::Result<()> {
        let human = self.options.human;
        let movers: Vec<Player> = self.positions[..self.positions.len() - 1]
            .iter()
            .map(Game::to_move)
            .collect();
        let Some(last) = movers.iter().rposition(|&p| p == human) else {
            return writeln!(self.out, "nothing to undo");
        };
        let plies = movers.len() - last;
        self.positions.truncate(last + 1);
        self.resigned = None;
        if let Err(e) = self.engine.undo(plies) {
            writeln!(self.out, "engine failed: {e}")?;
        }
        writeln!(
            self.out,
            "took back {plies} move{}",
            if plies == 1 { "" } else { "s" }
        )?;
        self.show()
    }
}

/// `first (X)` or `second (O)`: every board shows the first player as X.
fn side(player: Player) -> &'static str {
    match player {
        Player::First => "first (X)",
        Player::Second => "second (O)",
    }
}

/// The mark of a player on every board: X moves first.
fn mark(player: Player) -> char {
    match player {
        Player::First => 'X',
        Player::Second => 'O',
    }
}

/// The evaluation and top moves of a decision, for `who` (the side to move in `game`).
pub fn describe<G: Game>(game: &G, decision: &Decision, who: &str) -> String {
    let eval = match decision.value {
        Some(v) => format!(
            "{who} to win: {:.0}% (value {v:+.2})",
            50.0 * (f64::from(v) + 1.0)
        ),
        None => "no evaluation".into(),
    };
    let top: Vec<String> = decision
        .top
        .iter()
        .take(5)
        .map(|&(a, share)| format!("{} {:.0}%", game.action_name(a), 100.0 * share))
        .collect();
    format!("{eval}; top moves: {}", top.join(", "))
}
