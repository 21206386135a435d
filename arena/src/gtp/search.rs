//! The player's search run from the server until input arrives: the analysis commands'
//! streams (formats in [`super::analyze`]) and pondering on the opponent's time.

use std::io::{self, Write};

use rzero_engine::Player;
use rzero_engine::search::Search;

use super::analyze::{HeadView, MAX_ANALYSIS_NODES, Request, Stream};
use super::error::GtpError;
use super::input::Input;
use super::protocol::{Command, color_name, response};
use super::server::{Server, Watch};
use crate::games::ArenaGame;

impl<G: ArenaGame> Server<G> {
    /// Answers an analysis command, writing as the search goes: the `genmove` forms until the
    /// move's budget is spent, the others until the next line of input arrives (or the search
    /// can grow no further).
    pub(super) fn analyze(
        &mut self,
        command: &Command,
        request: Result<Request, GtpError>,
        input: &mut Input,
        out: &mut impl Write,
    ) -> io::Result<()> {
        let id = command.id.as_deref();
        let request = match request {
            Ok(request) => request,
            Err(failure) => {
                out.write_all(response(id, false, &failure.to_string()).as_bytes())?;
                return out.flush();
            }
        };
        let heads = match self.analysed(request.player) {
            Ok(game) => HeadView::of(&game, |positions| self.engine.auxiliary_heads(positions)),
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
                Err(failure) => stream.fail(&failure.to_string()),
            };
        }
        let game = match self.analysed(request.player) {
            Ok(game) => game,
            Err(failure) => return stream.fail(&failure.to_string()),
        };
        let searched = self.search_until_input(&game, input, &mut |search| {
            stream.watch(search);
            !stream.failed()
        });
        match searched {
            Ok(()) => stream.finish(None),
            Err(failure) => stream.fail(&failure.to_string()),
        }
    }

    /// Searches the position the opponent now faces until the next command arrives, so the
    /// next `genmove` finds the tree grown. A player without a search does not ponder; one
    /// that fails here fails again at its next move, where it is reported.
    pub(super) fn ponder(&mut self, input: &mut Input) {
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
    ) -> Result<(), GtpError> {
        loop {
            let (mut batches, mut full, mut stop) = (0u64, false, false);
            let searched = self.engine.search_watched(game, &mut |search| {
                batches += 1;
                full = search.tree_size() >= MAX_ANALYSIS_NODES;
                stop = !watch(search);
                !(full || stop || input.arrived())
            });
            searched.ok_or(GtpError::NoSearch)??;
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
    fn analysed(&self, player: Option<Player>) -> Result<G, GtpError> {
        let pass = player.map(|p| self.pass_for(p)).transpose()?.flatten();
        let game = pass.map_or_else(|| self.current().clone(), |(_, after)| after);
        if game.status().is_over() {
            return Err(GtpError::GameOver);
        }
        Ok(game)
    }
}
