//! What every binary's command line shares (feature `cli`): clap's derive API parses it, help
//! and version print and exit 0, and every failure is one line on stderr, `PROGRAM: message`,
//! with a bad flag's hint (its possible values, clap's tip) in parentheses after it.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

/// The exit status of a failure the command line did not cause.
pub const FAILURE: u8 = 1;
/// The exit status of bad usage: clap's errors, and a binary's own checks of its flags.
pub const USAGE: u8 = 2;

/// Parses the command line, or exits: 0 after help or the version, [`USAGE`] after a bad flag
/// (one line) or a missing subcommand (its help).
pub fn parse_or_exit<T: Parser>(program: &str) -> T {
    T::try_parse().unwrap_or_else(|e| {
        let code = match e.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => 0,
            ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                let _ = e.print();
                i32::from(USAGE)
            }
            _ => {
                eprintln!("{program}: {}", one_line(&e));
                i32::from(USAGE)
            }
        };
        if code == 0 {
            let _ = e.print();
        }
        std::process::exit(code)
    })
}

/// Clap's message on one line, without its `error: `: the error, then its possible values or
/// tip in parentheses where it has them.
pub fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("bad arguments");
    let mut first = first.strip_prefix("error: ").unwrap_or(first).to_owned();
    // A line ending in `:` (missing arguments) names what it lists on the next one.
    if first.ends_with(':')
        && let Some(item) = lines.next()
    {
        first = format!("{first} {item}");
    }
    let hint = lines.find_map(|l| {
        l.strip_prefix("tip: ")
            .or_else(|| l.strip_prefix('[').and_then(|l| l.strip_suffix(']')))
    });
    match hint {
        Some(hint) => format!("{first} ({hint})"),
        None => first,
    }
}

/// Prints `PROGRAM: message` on stderr and returns exit status `code`.
pub fn fail(program: &str, message: &str, code: u8) -> ExitCode {
    eprintln!("{program}: {message}");
    ExitCode::from(code)
}
