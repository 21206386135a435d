//! The server's input, read on a thread and handed over line by line, so that a command that
//! runs until the next one arrives (analysis) can notice it between search batches.

use std::io::{self, BufRead};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use super::protocol::lossy_lines;

/// Lines of the input, with a look-ahead of one.
pub struct Input {
    lines: Receiver<io::Result<String>>,
    next: Option<io::Result<String>>,
    closed: bool,
}

impl Input {
    /// Starts reading `input` on its own thread.
    pub fn spawn(input: impl BufRead + Send + 'static) -> Input {
        let (send, lines) = channel();
        std::thread::spawn(move || {
            for line in lossy_lines(input) {
                let failed = line.is_err();
                if send.send(line).is_err() || failed {
                    break;
                }
            }
        });
        Input {
            lines,
            next: None,
            closed: false,
        }
    }

    /// The next line, waiting for it; `None` at the end of the input.
    pub fn next_line(&mut self) -> Option<io::Result<String>> {
        self.next.take().or_else(|| self.lines.recv().ok())
    }

    /// Whether a line, or the end of the input, is waiting to be read.
    pub fn arrived(&mut self) -> bool {
        if self.next.is_some() || self.closed {
            return true;
        }
        match self.lines.try_recv() {
            Ok(line) => self.next = Some(line),
            Err(TryRecvError::Empty) => return false,
            Err(TryRecvError::Disconnected) => self.closed = true,
        }
        true
    }

    /// Waits until a line, or the end of the input, arrives (and leaves it to be read).
    pub fn wait(&mut self) {
        if !self.arrived() {
            match self.lines.recv() {
                Ok(line) => self.next = Some(line),
                Err(_) => self.closed = true,
            }
        }
    }
}
