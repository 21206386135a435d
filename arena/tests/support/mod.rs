//! Helpers shared by the player, match and binary tests.

pub mod session;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use rzero_arena::matches::MatchOptions;
use rzero_arena::matches::schedule::{Format, pairings};
use rzero_arena::spec::parse_all;
use rzero_engine::Game;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::{NetConfig, TrainConfig, Trainer};

/// GNU Go, where CI installs it.
pub const GNUGO: &str = "/usr/games/gnugo";

/// Whether GNU Go is installed; says so when it is not.
pub fn have_gnugo() -> bool {
    let found = Path::new(GNUGO).is_file();
    if !found {
        eprintln!("skipped: {GNUGO} is not installed (apt-get install gnugo)");
    }
    found
}

/// Runs a binary of this package with `args`, feeding `input` on stdin.
pub fn run(binary: &str, args: &[&str], input: &str) -> Output {
    let mut child = Command::new(binary)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{binary}: {e}"));
    let mut stdin = child.stdin.take().unwrap();
    // A binary that refuses its arguments exits without reading its input: the test then
    // checks that answer, so a closed pipe here is not a failure.
    if let Err(e) = stdin.write_all(input.as_bytes()) {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{binary}: {e}");
    }
    drop(stdin);
    child.wait_with_output().unwrap()
}

/// `arena` with `args`.
pub fn arena(args: &[&str]) -> Output {
    run(env!("CARGO_BIN_EXE_arena"), args, "")
}

/// `play` with `args` and `input` on stdin.
pub fn play(args: &[&str], input: &str) -> Output {
    run(env!("CARGO_BIN_EXE_play"), args, input)
}

/// stdout as text.
pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Asserts that `text` contains every one of `parts`.
pub fn assert_contains(text: &str, parts: &[&str]) {
    for part in parts {
        assert!(text.contains(part), "{part:?} missing from: {text}");
    }
}

/// stderr as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A match of `specs` (round robin) writing to `out`.
pub fn match_options(specs: &[&str], games: u64, out: &Path) -> MatchOptions {
    let players = parse_all(specs).unwrap();
    MatchOptions {
        pairings: pairings(players.len(), Format::RoundRobin),
        players,
        games,
        openings: 0,
        concurrency: 1,
        sprt: None,
        out: out.to_path_buf(),
        seed: 0,
        progress: false,
        device: Device::flex(),
    }
}

/// A fake GTP engine: a bash script answering every command with success, except `genmove`,
/// whose handling is `genmove` (bash; `$id` holds the command id).
pub fn fake_engine(dir: &Path, name: &str, genmove: &str) -> String {
    let script = format!(
        r#"while read -r line; do
  set -- $line
  id=""
  case "$1" in [0-9]*) id="$1"; shift;; esac
  case "$1" in
    protocol_version) printf '=%s 2\n\n' "$id";;
    list_commands) printf '=%s protocol_version\ngenmove\nplay\n\n' "$id";;
    quit) printf '=%s\n\n' "$id"; exit 0;;
    genmove) {genmove};;
    *) printf '=%s\n\n' "$id";;
  esac
done
"#
    );
    let path = dir.join(name);
    std::fs::write(&path, script).unwrap();
    format!("gtp:bash {}", path.display())
}

/// Saves an untrained network for `game` as a checkpoint at `dir`.
pub fn checkpoint<G: Game>(game: &G, dir: &Path, seed: u64, iteration: u64) {
    let config = NetConfig::default_for(game);
    let trainer = Trainer::new(config, TrainConfig::default(), seed).unwrap();
    trainer
        .save_checkpoint(dir, game, iteration, "test".into())
        .unwrap();
}

/// A self-play run directory holding checkpoints of `game` for `iterations`.
pub fn fake_run<G: Game>(game: &G, root: &Path, iterations: &[u64]) -> PathBuf {
    for (i, &it) in iterations.iter().enumerate() {
        let dir = root.join("checkpoints").join(format!("iter-{it:06}"));
        checkpoint(game, &dir, i as u64, it);
    }
    std::fs::write(root.join("state.json"), "{}\n").unwrap();
    let last = iterations.last().unwrap();
    std::fs::write(root.join("latest"), format!("iter-{last:06}\n")).unwrap();
    root.to_path_buf()
}
