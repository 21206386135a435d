//! Loading a user's (partial) config file on top of a preset, with one-line error messages.

use std::path::Path;

use toml::{Table, Value};

use super::validate::{self, Invalid};
use super::{Config, ConfigError, GameKind, Overrides, presets};

/// The effective configuration: the game's preset, then `file` (only the keys it sets), then the
/// flags in `overrides`. Fails with one line naming the file and key, or the flag, at fault.
pub fn resolve(file: Option<&Path>, overrides: &Overrides) -> Result<Config, ConfigError> {
    let user = match file {
        Some(path) => Some((path, parse_table(path, &read_text(path)?)?)),
        None => None,
    };
    let file_game = match &user {
        Some((path, table)) => game_in_file(path, table)?,
        None => None,
    };
    let game = overrides.game.or(file_game).ok_or_else(|| {
        ConfigError::Invalid("no game given: pass --game or set [game] name in --config".into())
    })?;
    let mut config = match user {
        Some((path, mut table)) => {
            if file_game.is_some_and(|g| g != game) {
                // The flag switched games: the file's board size, komi and inputs were for the other one.
                drop_game_variant(&mut table);
            }
            let size = overrides.size.or_else(|| size_in_file(&table));
            merge_onto_preset(path, game, size, table)?
        }
        None => presets::preset(game, overrides.size),
    };
    overrides.apply(&mut config)?;
    validate::validate(&config).map_err(|bad| blame(&bad, file, overrides))?;
    Ok(config)
}

/// Attributes a broken rule to the flag that set the key, else to the file, else to nobody.
fn blame(bad: &Invalid, file: Option<&Path>, overrides: &Overrides) -> ConfigError {
    match (overrides.flag_for(bad.key), file) {
        (Some(flag), _) => ConfigError::Invalid(format!("{flag}: {bad}")),
        (None, Some(path)) => ConfigError::File {
            path: path.to_owned(),
            message: bad.to_string(),
        },
        (None, None) => ConfigError::Invalid(bad.to_string()),
    }
}

/// Reads a file as text, naming it on failure.
pub(super) fn read_text(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.to_owned(),
        source,
    })
}

/// One line for a TOML error: `file:line:col: message` when the error has a position, else
/// `file: key.path: message` when it names a key.
pub(super) fn file_error(path: &Path, text: &str, error: &toml::de::Error) -> ConfigError {
    let message = error.message().trim().replace('\n', " ");
    let message = match error.span() {
        Some(span) => {
            let (line, col) = line_col(text, span.start);
            format!("line {line}, column {col}: {message}")
        }
        None => match key_path(error) {
            Some(key) => format!("{key}: {message}"),
            None => message,
        },
    };
    ConfigError::File {
        path: path.to_owned(),
        message,
    }
}

fn parse_table(path: &Path, text: &str) -> Result<Table, ConfigError> {
    text.parse::<Table>()
        .map_err(|e| file_error(path, text, &e))
}

/// The 1-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The dotted key an error from deserializing a [`Table`] is about (`toml` ends its display
/// with "in `search.kind`").
fn key_path(error: &toml::de::Error) -> Option<String> {
    let shown = error.to_string();
    let last = shown.lines().rev().find(|l| !l.trim().is_empty())?;
    let key = last.trim().strip_prefix("in `")?.strip_suffix('`')?;
    Some(key.to_owned())
}

fn game_in_file(path: &Path, table: &Table) -> Result<Option<GameKind>, ConfigError> {
    let Some(name) = table.get("game").and_then(|g| g.get("name")) else {
        return Ok(None);
    };
    let bad = |message: String| ConfigError::File {
        path: path.to_owned(),
        message: format!("game.name: {message}"),
    };
    match name.as_str() {
        Some(text) => text
            .parse()
            .map(Some)
            .map_err(|e: rzero_games::UnknownGame| bad(e.to_string())),
        None => Err(bad(format!("expected a string, found {name}"))),
    }
}

fn size_in_file(table: &Table) -> Option<usize> {
    let size = table.get("game")?.get("size")?.as_integer()?;
    usize::try_from(size).ok()
}

fn drop_game_variant(table: &mut Table) {
    if let Some(Value::Table(game)) = table.get_mut("game") {
        game.remove("size");
        game.remove("komi");
        game.remove("inputs");
        game.remove("name");
    }
}

/// Lays the file's keys over the preset and deserializes the result, so unknown keys and
/// values of the wrong type are reported with their dotted path.
fn merge_onto_preset(
    path: &Path,
    game: GameKind,
    size: Option<usize>,
    file: Table,
) -> Result<Config, ConfigError> {
    let preset = presets::preset(game, size);
    let mut merged = Table::try_from(&preset).expect("a Config always converts to a TOML table");
    merge(&mut merged, file);
    merged
        .try_into()
        .map_err(|e: toml::de::Error| file_error(path, "", &e))
}

/// Recursively overwrites `base` with `top`: tables merge, everything else replaces.
fn merge(base: &mut Table, top: Table) {
    for (key, value) in top {
        match (base.get_mut(&key), value) {
            (Some(Value::Table(inner)), Value::Table(top_inner)) => merge(inner, top_inner),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let text = "a = 1\nbc = x\n";
        assert_eq!(line_col(text, 0), (1, 1));
        assert_eq!(line_col(text, 11), (2, 6));
    }

    #[test]
    fn merge_keeps_unset_keys_and_replaces_set_ones() {
        let mut base: Table = "[s]\na = 1\nb = 2\n".parse().unwrap();
        let top: Table = "[s]\nb = 3\n[t]\nc = 4\n".parse().unwrap();
        merge(&mut base, top);
        let expected: Table = "[s]\na = 1\nb = 3\n[t]\nc = 4\n".parse().unwrap();
        assert_eq!(base, expected);
    }
}
