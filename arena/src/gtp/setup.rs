//! Setting the game up: `boardsize` and `komi`, Go's handicap stones, and the game as SGF
//! (`printsgf` out, `loadsgf` in).

use std::path::Path;

use super::error::GtpError;
use super::handicap;
use super::protocol::color_name;
use super::server::{Answer, Server};
use crate::formats::sgf_read::{GoRecord, read_go};
use crate::games::ArenaGame;

impl<G: ArenaGame> Server<G> {
    pub(super) fn boardsize(&mut self, size: Option<&str>) -> Answer {
        let size: usize = size
            .and_then(|s| s.parse().ok())
            .ok_or(GtpError::SizeNotInteger)?;
        self.set_size(size)
    }

    /// Changes the board size and clears the board, unless the game or the player cannot take
    /// the size.
    fn set_size(&mut self, size: usize) -> Answer {
        let start = G::resized(&self.start, size).map_err(|_| GtpError::UnacceptableSize)?;
        let old = std::mem::replace(&mut self.start, start);
        if self.new_game().is_err() {
            self.start = old;
            self.new_game()?;
            return Err(GtpError::UnacceptableSize);
        }
        Ok(String::new())
    }

    pub(super) fn komi(&mut self, komi: Option<&str>) -> Answer {
        let komi: f32 = komi
            .and_then(|k| k.parse().ok())
            .filter(|k: &f32| k.is_finite())
            .ok_or(GtpError::KomiNotFloat)?;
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

    /// `fixed_handicap N` (the specification's layout) and `place_free_handicap N` (the same
    /// points: the engine may place fewer than asked, at most the layout's maximum): black
    /// stones on the empty board, white then to move.
    pub(super) fn handicap(&mut self, stones: Option<&str>, free: bool) -> Answer {
        let size = self.start.go_size().ok_or(GtpError::UnknownCommand)?;
        let stones: usize = stones
            .and_then(|s| s.parse().ok())
            .ok_or(GtpError::InvalidStones)?;
        if !self.moves.is_empty() {
            return Err(GtpError::BoardNotEmpty);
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
    pub(super) fn set_free_handicap(&mut self, vertices: &[String]) -> Answer {
        if !self.moves.is_empty() {
            return Err(GtpError::BoardNotEmpty);
        }
        if vertices.len() < 2 {
            return Err(GtpError::InvalidStones);
        }
        self.place_handicap(vertices)?;
        Ok(String::new())
    }

    /// Plays `vertices` for black (white passing between them); all or none.
    fn place_handicap(&mut self, vertices: &[String]) -> Result<(), GtpError> {
        for vertex in vertices {
            if let Err(why) = self.play(Some("b"), Some(vertex.as_str())) {
                while !self.moves.is_empty() {
                    self.undo()?;
                }
                let (why, vertex) = (Box::new(why), vertex.clone());
                return Err(GtpError::Handicap { why, vertex });
            }
        }
        Ok(())
    }

    /// `printsgf [FILE]`: the game so far as SGF, as the response or into `FILE` (written whole
    /// or not at all).
    pub(super) fn printsgf(&mut self, file: Option<&str>) -> Answer {
        let game = self.current().clone();
        let moves: Vec<String> = (self.positions.iter().zip(&self.moves))
            .map(|(position, &(action, _))| position.action_name(action))
            .collect();
        let result = if game.status().is_over() {
            self.scored_end()?.score
        } else {
            "?".into()
        };
        let sgf = self.start.moves_sgf(&moves, &result);
        let sgf = sgf.ok_or(GtpError::UnknownCommand)??;
        let Some(file) = file else {
            return Ok(sgf);
        };
        let text = format!("{sgf}\n");
        rzero_engine::atomic::write(Path::new(file), text.as_bytes()).map_err(|source| {
            let file = file.to_string();
            GtpError::Write { file, source }
        })?;
        Ok(String::new())
    }

    /// `loadsgf FILE [MOVE]`: the game of an SGF record, its board size and komi, setup stones
    /// and moves, up to the position before move `MOVE` (1-based, as GTP counts) or to its end.
    /// All or nothing: where the file cannot be read or played, the game stays as it was.
    pub(super) fn loadsgf(&mut self, file: Option<&str>, number: Option<&str>) -> Answer {
        let file = file.ok_or(GtpError::MissingFile)?;
        let number = match number {
            Some(n) => n.parse().map_err(|_| GtpError::MoveNumberNotInteger)?,
            None => usize::MAX,
        };
        let text = std::fs::read_to_string(file).map_err(|_| GtpError::CannotLoad)?;
        let record = read_go(&text).map_err(GtpError::BadRecord)?;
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
            let vertex = &stone.vertex;
            self.play(Some(colour), Some(vertex)).map_err(|why| {
                let (why, vertex) = (Box::new(why), vertex.clone());
                GtpError::IllegalInFile {
                    colour,
                    vertex,
                    why,
                }
            })?;
        }
        Ok(String::new())
    }
}
