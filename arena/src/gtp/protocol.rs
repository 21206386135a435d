//! GTP v2 lines: commands in, responses out.

use std::io::{self, BufRead};

use rzero_engine::Player;

/// The lines of `input` (without `\n` or `\r\n`), read as bytes and decoded lossily, so bytes
/// that are not UTF-8 become U+FFFD instead of ending the input.
pub fn lossy_lines(mut input: impl BufRead) -> impl Iterator<Item = io::Result<String>> {
    let mut buffer = Vec::new();
    std::iter::from_fn(move || {
        buffer.clear();
        match input.read_until(b'\n', &mut buffer) {
            Ok(0) => None,
            Ok(_) => {
                let end = buffer.strip_suffix(b"\n").unwrap_or(&buffer);
                let end = end.strip_suffix(b"\r").unwrap_or(end);
                Some(Ok(String::from_utf8_lossy(end).into_owned()))
            }
            Err(e) => Some(Err(e)),
        }
    })
}

/// One command: its optional numeric id, its name and its arguments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Command {
    /// The id to echo in the response.
    pub id: Option<String>,
    /// The command name.
    pub name: String,
    /// The arguments.
    pub args: Vec<String>,
}

/// GTP's preprocessing of one input line (LF ends it): control characters (ASCII 0-31 and 127)
/// other than HT dropped, CR among them, so CRLF input works; HT made a space; everything from
/// `#` on cut.
pub fn preprocess(line: &str) -> String {
    line.split('#')
        .next()
        .unwrap_or("")
        .chars()
        .filter_map(|c| match c {
            '\t' => Some(' '),
            c if c.is_ascii_control() => None,
            c => Some(c),
        })
        .collect()
}

/// Parses one input line after [`preprocess`]: words are separated by spaces (GTP's whitespace
/// once tabs are spaces); `None` when no word is left (an empty line).
pub fn parse_command(line: &str) -> Option<Command> {
    let cleaned = preprocess(line);
    let mut words = cleaned
        .split(' ')
        .filter(|w| !w.is_empty())
        .map(str::to_string);
    let first = words.next()?;
    let (id, name) = if first.bytes().all(|b| b.is_ascii_digit()) {
        (Some(first), words.next().unwrap_or_default())
    } else {
        (None, first)
    };
    Some(Command {
        id,
        name,
        args: words.collect(),
    })
}

/// A success (`= text`) or failure (`? text`) response, with the id echoed and the blank line
/// that ends it. Blank lines inside `text` are dropped: they would end the response early.
pub fn response(id: Option<&str>, ok: bool, text: &str) -> String {
    let mark = if ok { '=' } else { '?' };
    let body: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let lead = if text.starts_with('\n') { "\n" } else { "" };
    format!("{mark}{} {lead}{}\n\n", id.unwrap_or(""), body.join("\n"))
}

/// The player a GTP colour names: `b`/`black` the first, `w`/`white` the second.
pub fn parse_color(text: &str) -> Option<Player> {
    match text.to_ascii_lowercase().as_str() {
        "b" | "black" => Some(Player::First),
        "w" | "white" => Some(Player::Second),
        _ => None,
    }
}

/// The GTP colour of a player: `b` or `w`.
pub fn color_name(player: Player) -> &'static str {
    match player {
        Player::First => "b",
        Player::Second => "w",
    }
}

/// A response read from an engine: success or failure, and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reply {
    /// `=` (true) or `?` (false).
    pub ok: bool,
    /// The text after the mark and id, lines joined by `\n`.
    pub text: String,
}

/// Parses the lines of one engine response (without the blank line ending it).
pub fn parse_reply(lines: &[String]) -> Option<Reply> {
    let first = lines.first()?;
    let ok = match first.chars().next()? {
        '=' => true,
        '?' => false,
        _ => return None,
    };
    let rest = first[1..].trim_start_matches(|c: char| c.is_ascii_digit());
    let mut text = rest.trim().to_string();
    for line in &lines[1..] {
        text.push('\n');
        text.push_str(line);
    }
    Some(Reply { ok, text })
}
