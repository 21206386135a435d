//! What the two binaries share: argument errors as one line, library errors as their one-line
//! message, and exit codes.

use std::process::ExitCode;

use clap::Parser;
use clap::error::ErrorKind;

use rzero_engine::network::DeviceChoice;
use rzero_engine::network::burn::tensor::Device;

use crate::analysis::AnalysisError;
use crate::formats::ratings::RatingsError;
use crate::formats::records::RecordError;
use crate::games::GameError;
use crate::matches::MatchError;
use crate::models::UnpackError;
use crate::players::PlayerError;
use crate::spec::SpecError;

/// Lets a binary's `?` turn each library error into the one line it prints.
macro_rules! one_line {
    ($($error:ty),* $(,)?) => {
        $(impl From<$error> for String {
            fn from(e: $error) -> String {
                e.to_string()
            }
        })*
    };
}

one_line!(
    AnalysisError,
    GameError,
    MatchError,
    PlayerError,
    RatingsError,
    RecordError,
    SpecError,
    UnpackError,
);

/// Opens the device of `--device`, failing with the line the binaries print.
pub fn open_device(device: DeviceChoice) -> Result<Device, String> {
    device.open().map_err(|e| e.to_string())
}

/// Parses the command line; help and version print and exit 0, errors print one line
/// (`PROGRAM: what is wrong`) and exit 2.
pub fn parse_or_exit<T: Parser>(program: &str) -> T {
    match T::try_parse() {
        Ok(args) => args,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            let _ = e.print();
            std::process::exit(0);
        }
        Err(e) if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            std::process::exit(2);
        }
        Err(e) => {
            eprintln!("{program}: {}", first_line(&e.render().to_string()));
            std::process::exit(2);
        }
    }
}

/// The first non-empty line of a clap message, without its `error: ` prefix; a line ending in
/// `:` (a list follows) takes the first item along.
fn first_line(text: &str) -> String {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let line = lines.next().unwrap_or("bad arguments");
    let line = line.trim_start_matches("error: ");
    match (line.ends_with(':'), lines.next()) {
        (true, Some(item)) => format!("{line} {item}"),
        _ => line.to_string(),
    }
}

/// Prints `PROGRAM: message` on stderr and returns the failure exit code.
pub fn fail(program: &str, message: &str) -> ExitCode {
    eprintln!("{program}: {message}");
    ExitCode::FAILURE
}
