//! `selfplay`'s parsers of outside input fed arbitrary and damaged bytes: TOML configs (alone,
//! over a preset, and in a run directory being resumed) and replay chunks. An error or a valid
//! value, never a panic; a failed read or resume leaves every file as it was.

use crate::common;

use proptest::prelude::*;
use rzero_engine::hash::fnv1a64;
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::config::resolve;
use rzero_selfplay::replay::{
    CHUNK_FORMAT, ChunkHeader, ChunkSpec, ReplayError, read_chunk, read_header, write_chunk,
};
use rzero_selfplay::rundir;
use rzero_selfplay::{Config, GameKind, Overrides};

use crate::fuzz::{damaged, noise, snapshot};

/// A preset's TOML as `selfplay` writes it.
fn preset_toml(game: GameKind) -> Vec<u8> {
    Config::preset(game, None).unwrap().to_toml().into_bytes()
}

/// Config text: arbitrary bytes, a damaged preset, or a preset with one key given an
/// arbitrary TOML value.
fn config_bytes() -> impl Strategy<Value = Vec<u8>> {
    let value = prop_oneof![
        any::<i64>().prop_map(|n| n.to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("\"go\"".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ a = 1 }".to_string()),
        Just("true".to_string()),
    ];
    let key = prop::sample::select(
        &[
            "[game]\nname",
            "[game]\nsize",
            "[game]\nkomi",
            "[run]\niterations",
            "[run]\nhours",
            "[search]\nsimulations",
            "[search]\ndirichlet_alpha",
            "[search]\nfull_search_fraction",
            "[search]\nleaves_per_batch",
            "[network]\nblocks",
            "[network]\nchannels",
            "[replay]\nwindow_min",
            "[replay]\nwindow_max",
            "[training]\nbatch_size",
            "[training]\nlearning_rate",
            "[selfplay]\nthreads",
            "[selfplay]\nparallel_games",
            "[evaluation]\nevery",
            "[bogus]\nkey",
        ][..],
    );
    prop_oneof![
        noise(200),
        damaged(preset_toml(GameKind::TicTacToe)),
        damaged(preset_toml(GameKind::Go)),
        (key, value).prop_map(|(key, value)| format!("{key} = {value}\n").into_bytes()),
    ]
}

/// A run's file (under `rundir::create`'s names) as created, for the tic-tac-toe preset.
fn created(name: &str) -> Vec<u8> {
    let config = Config::preset(GameKind::TicTacToe, None).unwrap();
    match name {
        "config.toml" => config.to_toml().into_bytes(),
        "state.json" => {
            let state = serde_json::to_string_pretty(&rundir::initial_state(&config)).unwrap();
            format!("{state}\n").into_bytes()
        }
        _ => b"iter-000000\n".to_vec(),
    }
}

/// Which run file to replace, and with what: arbitrary bytes or the real file damaged.
fn run_file() -> impl Strategy<Value = (&'static str, Vec<u8>)> {
    let names = prop::sample::select(&["config.toml", "state.json", "latest"][..]);
    names.prop_flat_map(|name| {
        let bytes = prop_oneof![noise(100), damaged(created(name)),];
        (Just(name), bytes)
    })
}

/// A real tic-tac-toe chunk's bytes, and its spec.
fn chunk_bytes() -> (Vec<u8>, ChunkSpec) {
    let game = TicTacToe::default();
    let spec = ChunkSpec::of(&game);
    let dir = common::tempdir();
    let path = dir.path().join("chunk.bin");
    write_chunk(&path, &spec, 3, &common::random_samples(&game, 2, 1)).unwrap();
    (std::fs::read(&path).unwrap(), spec)
}

/// A chunk with a well-formed header (its length and checksum right) over `payload`, so the
/// payload decoder itself sees arbitrary bytes.
fn chunk_around(payload: &[u8], samples: u64, spec: &ChunkSpec) -> Vec<u8> {
    let header = ChunkHeader {
        format: CHUNK_FORMAT,
        spec: spec.clone(),
        iteration: 1,
        samples,
        payload_len: payload.len() as u64,
        checksum: fnv1a64(payload),
    };
    let header = bincode::serde::encode_to_vec(&header, bincode::config::standard()).unwrap();
    let mut bytes = b"RZREPLAY".to_vec();
    bytes.extend((header.len() as u32).to_le_bytes());
    bytes.extend(header);
    bytes.extend(payload);
    bytes
}

/// Reads `bytes` as a chunk file: an error is one line and the directory is unchanged.
fn read_as_chunk(bytes: &[u8], spec: &ChunkSpec) -> Result<(), TestCaseError> {
    let dir = common::tempdir();
    let path = dir.path().join("chunk-000001.bin");
    std::fs::write(&path, bytes).unwrap();
    let before = snapshot(dir.path());
    let errors = [
        read_chunk(&path, spec).map(|c| c.header),
        read_header(&path),
    ];
    for e in errors.into_iter().filter_map(Result::err) {
        prop_assert!(!e.to_string().contains('\n'), "{}", e);
        prop_assert!(!matches!(e, ReplayError::BadSample { .. }), "{}", e);
    }
    prop_assert_eq!(snapshot(dir.path()), before);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn config_files_resolve_or_fail_in_one_line(bytes in config_bytes(), go: bool) {
        let dir = common::tempdir();
        let path = dir.path().join("run.toml");
        std::fs::write(&path, &bytes).unwrap();
        let before = snapshot(dir.path());
        let flags = Overrides {
            game: go.then_some(GameKind::Go),
            ..Overrides::default()
        };
        match resolve(Some(&path), &flags) {
            Ok(config) => prop_assert!(config.validate().is_ok()),
            Err(e) => prop_assert!(!e.to_string().contains('\n'), "{}", e),
        }
        if let Ok(text) = std::str::from_utf8(&bytes)
            && let Ok(config) = Config::from_toml(text, &path)
        {
            prop_assert!(config.validate().is_ok());
        }
        prop_assert_eq!(snapshot(dir.path()), before);
    }

    #[test]
    fn arbitrary_and_damaged_chunks_are_refused_in_one_line(
        noise in noise(300),
        edits in damaged(chunk_bytes().0),
        samples in 0u64..4,
    ) {
        let spec = chunk_bytes().1;
        read_as_chunk(&noise, &spec)?;
        read_as_chunk(&edits, &spec)?;
        read_as_chunk(&chunk_around(&noise, samples, &spec), &spec)?;
    }
}

proptest! {
    // Each case creates a run directory, syncing its files: fewer cases.
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_damaged_run_resumes_or_fails_and_writes_nothing((name, bytes) in run_file()) {
        let dir = common::tempdir();
        let root = dir.path().join("run");
        let config = Config::preset(GameKind::TicTacToe, None).unwrap();
        let run = rundir::create(&root, &config).unwrap();
        for file in ["config.toml", "state.json"] {
            prop_assert_eq!(std::fs::read(root.join(file)).unwrap(), created(file));
        }
        std::fs::create_dir(run.checkpoint_dir(0)).unwrap();
        std::fs::write(root.join(name), &bytes).unwrap();
        let before = snapshot(dir.path());
        if let Err(e) = run.latest_checkpoint() {
            prop_assert!(!e.to_string().contains('\n'), "{}", e);
        }
        match rundir::resume(&root, &Overrides::default()) {
            Err(e) => {
                prop_assert!(!e.to_string().contains('\n'), "{}", e);
                prop_assert_eq!(snapshot(dir.path()), before);
            }
            Ok(resumed) => prop_assert!(resumed.config.validate().is_ok()),
        }
    }
}
