//! The server's clock: `time_settings`, `kgs-time_settings` and `time_left` set it, and each
//! `genmove` gets its share of the time left.

use std::time::Duration;

use rzero_engine::Player;

use super::error::GtpError;
use super::server::{Answer, Server};
use crate::games::ArenaGame;

/// Moves assumed left in the main time, to split it into a time per move.
const MOVES_IN_MAIN_TIME: f64 = 30.0;
/// The longest time per move a clock gives (as long as a spec's `time=` may be): any longer
/// would overflow the players' deadlines.
const MAX_MOVE_SECONDS: f64 = 1e6;

/// The clock the controller set: `time_settings` and the latest `time_left` per colour.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Clock {
    /// Main time, byo-yomi time and byo-yomi stones, as set.
    settings: Option<(f64, f64, u32)>,
    /// Time and stones left, per player index.
    left: [Option<(f64, u32)>; 2],
}

impl Clock {
    /// The time to spend on the next move of `player`; `None` for no limit.
    pub(super) fn per_move(&self, player: Player) -> Option<Duration> {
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

impl<G: ArenaGame> Server<G> {
    pub(super) fn time_settings(&mut self, args: &[String]) -> Answer {
        let [main, byo, stones] = args else {
            return Err(GtpError::Syntax);
        };
        let (Some(main), Some(byo), Ok(stones)) = (seconds(main), seconds(byo), stones.parse())
        else {
            return Err(GtpError::Syntax);
        };
        if main < 0.0 || byo < 0.0 {
            return Err(GtpError::Syntax);
        }
        self.clock = Clock {
            settings: Some((main, byo, stones)),
            left: [None; 2],
        };
        Ok(String::new())
    }

    /// KGS's time systems onto the clock: `none`, `absolute MAIN`, `byoyomi MAIN PERIOD
    /// PERIODS` (a period a move, so as Canadian with one stone) and `canadian MAIN BYO STONES`.
    pub(super) fn kgs_time_settings(&mut self, args: &[String]) -> Answer {
        let Some((system, numbers)) = args.split_first() else {
            return Err(GtpError::Syntax);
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
            _ => Err(GtpError::Syntax),
        }
    }

    pub(super) fn time_left(&mut self, args: &[String]) -> Answer {
        let [color, time, stones] = args else {
            return Err(GtpError::Syntax);
        };
        let player = super::server::color(Some(color))?;
        let time = seconds(time).ok_or(GtpError::Syntax)?;
        let stones: u32 = stones.parse().map_err(|_| GtpError::Syntax)?;
        self.clock.left[player.index()] = Some((time.max(0.0), stones));
        Ok(String::new())
    }
}

/// A clock's number of seconds: finite (`inf` and `NaN` parse as floats but are no time).
fn seconds(text: &str) -> Option<f64> {
    text.parse().ok().filter(|s: &f64| s.is_finite())
}
