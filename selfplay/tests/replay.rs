//! Replay chunks (round trip, refusal of other games and damaged files), the window (bounded,
//! newest kept, rebuilt from chunks) and symmetry augmentation, checked against the game rules.

use crate::common;

use std::fs;

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::{Game, Symmetry};
use rzero_games::connect4::Connect4;
use rzero_games::go::{Go, GoConfig};
use rzero_games::tictactoe::TicTacToe;
use rzero_selfplay::replay::{
    ChunkSpec, ReplayError, ReplayWindow, Sample, read_chunk, read_header, write_chunk,
};

fn ttt_spec() -> ChunkSpec {
    ChunkSpec::of(&TicTacToe::default())
}

/// The value target that is the game's outcome, so a batch shows which samples it drew.
fn outcome(z: f32, _root_value: f32) -> f32 {
    z
}

fn id_sample(id: u64) -> Sample {
    let game = TicTacToe::default();
    common::sample_of(&game, 0.0, id)
}

#[test]
fn chunks_round_trip_for_every_game() {
    let dir = common::tempdir();
    let go = Go::new(GoConfig::with_size(5));
    let cases = [
        (
            ChunkSpec::of(&TicTacToe::default()),
            common::random_samples(&TicTacToe::default(), 20, 1),
        ),
        (
            ChunkSpec::of(&Connect4::default()),
            common::random_samples(&Connect4::default(), 5, 2),
        ),
        (ChunkSpec::of(&go), common::random_samples(&go, 2, 3)),
    ];
    for (spec, samples) in cases {
        let path = dir.path().join(format!("{}.bin", spec.game));
        let bytes = write_chunk(&path, &spec, 12, &samples).unwrap();
        assert_eq!(fs::metadata(&path).unwrap().len() as usize, bytes);
        let chunk = read_chunk(&path, &spec).unwrap();
        assert_eq!(chunk.samples, samples);
        assert_eq!(
            (chunk.header.iteration, chunk.header.samples),
            (12, samples.len() as u64)
        );
        assert_eq!(read_header(&path).unwrap(), chunk.header);
        assert!(
            samples.iter().all(Sample::is_packed),
            "binary planes are bit-packed"
        );
    }
}

#[test]
fn a_format_1_chunk_of_an_earlier_build_still_reads_without_the_new_targets() {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/chunk-format1-tictactoe.bin"
    );
    let chunk = read_chunk(std::path::Path::new(fixture), &ttt_spec()).unwrap();
    assert_eq!((chunk.header.format, chunk.header.iteration), (1, 0));
    assert_eq!(chunk.samples.len() as u64, chunk.header.samples);
    assert!(
        chunk.samples.len() >= 15,
        "three games of at least five plies"
    );
    for s in &chunk.samples {
        assert!(s.ownership.is_empty() && s.score.is_none());
        assert!([-1.0, 0.0, 1.0].contains(&s.z));
        assert!((s.policy.iter().sum::<f32>() - 1.0).abs() < 1e-4);
    }
    // Written again, it is a current chunk with the same samples.
    let dir = common::tempdir();
    let path = dir.path().join("chunk-000000.bin");
    write_chunk(&path, &ttt_spec(), 0, &chunk.samples).unwrap();
    let again = read_chunk(&path, &ttt_spec()).unwrap();
    assert_eq!(again.header.format, rzero_selfplay::replay::CHUNK_FORMAT);
    assert_eq!(again.samples, chunk.samples);
}

#[test]
fn a_chunk_of_another_game_is_refused() {
    let dir = common::tempdir();
    let path = dir.path().join("chunk-000000.bin");
    write_chunk(
        &path,
        &ttt_spec(),
        0,
        &common::random_samples(&TicTacToe::default(), 3, 1),
    )
    .unwrap();
    let err = read_chunk(&path, &ChunkSpec::of(&Connect4::default())).unwrap_err();
    assert!(matches!(err, ReplayError::WrongGame { .. }), "{err}");
    let text = err.to_string();
    assert!(
        text.contains("tictactoe") && text.contains("connect4"),
        "{text}"
    );
    // Same game name, other board: refused too.
    let go5 = ChunkSpec::of(&Go::new(GoConfig::with_size(5)));
    let go7 = ChunkSpec::of(&Go::new(GoConfig::with_size(7)));
    let samples = common::random_samples(&Go::new(GoConfig::with_size(5)), 1, 4);
    write_chunk(&path, &go5, 0, &samples).unwrap();
    assert!(matches!(
        read_chunk(&path, &go7),
        Err(ReplayError::WrongGame { .. })
    ));
}

#[test]
fn truncated_or_damaged_chunks_are_refused() {
    let dir = common::tempdir();
    let path = dir.path().join("chunk-000001.bin");
    let samples = common::random_samples(&TicTacToe::default(), 10, 5);
    write_chunk(&path, &ttt_spec(), 1, &samples).unwrap();
    let whole = fs::read(&path).unwrap();
    for cut in [0, 5, 11, 20, whole.len() / 2, whole.len() - 1] {
        fs::write(&path, &whole[..cut]).unwrap();
        let err = read_chunk(&path, &ttt_spec()).unwrap_err();
        assert!(
            matches!(err, ReplayError::Corrupt { .. }),
            "cut at {cut}: {err}"
        );
    }
    fs::write(&path, &whole[..whole.len() - 1]).unwrap();
    let err = read_chunk(&path, &ttt_spec()).unwrap_err().to_string();
    assert!(
        err.contains("truncated") && err.contains("chunk-000001.bin"),
        "{err}"
    );
    let mut flipped = whole.clone();
    let last = flipped.len() - 3;
    flipped[last] ^= 0x10;
    fs::write(&path, &flipped).unwrap();
    let err = read_chunk(&path, &ttt_spec()).unwrap_err().to_string();
    assert!(err.contains("checksum"), "{err}");
}

#[test]
fn a_sample_of_the_wrong_shape_is_not_written() {
    let dir = common::tempdir();
    let c4 = common::random_samples(&Connect4::default(), 1, 1);
    let path = dir.path().join("chunk-000000.bin");
    assert!(write_chunk(&path, &ttt_spec(), 0, &c4).is_err());
    assert!(!path.exists());
}

#[test]
fn the_window_is_bounded_and_keeps_the_newest() {
    let mut window = ReplayWindow::new(ttt_spec(), 5);
    window.extend((0..13).map(id_sample));
    let ids: Vec<u64> = window.iter().map(|s| s.game_id).collect();
    assert_eq!(ids, [8, 9, 10, 11, 12]);
    window.set_capacity(3);
    let ids: Vec<u64> = window.iter().map(|s| s.game_id).collect();
    assert_eq!(ids, [10, 11, 12]);
    window.set_capacity(10);
    window.extend((13..15).map(id_sample));
    assert_eq!(window.len(), 5);
}

#[test]
fn the_window_is_rebuilt_from_the_newest_chunks() {
    let dir = common::tempdir();
    let spec = ttt_spec();
    for iteration in 0..5u64 {
        let samples: Vec<Sample> = (0..4).map(|k| id_sample(iteration * 10 + k)).collect();
        let path = dir.path().join(format!("chunk-{iteration:06}.bin"));
        write_chunk(&path, &spec, iteration, &samples).unwrap();
    }
    // Iteration 3's chunk is damaged; iteration 4 is not done yet (resume at 4).
    let damaged = dir.path().join("chunk-000003.bin");
    let bytes = fs::read(&damaged).unwrap();
    fs::write(&damaged, &bytes[..bytes.len() - 2]).unwrap();
    let other = common::random_samples(&Connect4::default(), 1, 1);
    let c4 = dir.path().join("chunk-000002.bin");
    write_chunk(&c4, &ChunkSpec::of(&Connect4::default()), 2, &other).unwrap();
    let (window, warnings) = ReplayWindow::load_recent(dir.path(), spec, 6, 4).unwrap();
    let ids: Vec<u64> = window.iter().map(|s| s.game_id).collect();
    assert_eq!(
        ids,
        [2, 3, 10, 11, 12, 13],
        "chunks 1 and 0, newest last, capped at 6"
    );
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings.iter().any(|w| w.contains("chunk-000003.bin")));
    assert!(warnings.iter().any(|w| w.contains("connect4")));
}

#[test]
fn sampling_is_seeded_and_uniform() {
    let mut window = ReplayWindow::new(ttt_spec(), 10);
    window.extend((0..10).map(id_sample));
    let draw = |seed| {
        let batch = window
            .sample_batch(&mut SmallRng::seed_from_u64(seed), 64, &[], outcome)
            .unwrap();
        batch.len()
    };
    assert_eq!(draw(1), 64);
    let mut window = ReplayWindow::new(ttt_spec(), 10);
    // Mark each sample by its outcome so the batch shows which one was drawn.
    window.extend((0..10).map(|i| common::sample_of(&TicTacToe::default(), i as f32, i)));
    let batch_of =
        |seed| window.sample_batch(&mut SmallRng::seed_from_u64(seed), 20_000, &[], outcome);
    let batch = batch_of(7).unwrap();
    assert_eq!(
        batch.value,
        batch_of(7).unwrap().value,
        "same seed, same batch"
    );
    let mut counts = [0usize; 10];
    for &z in &batch.value {
        counts[z as usize] += 1;
    }
    // Expected 2,000 each, standard deviation ~42: allow 5 deviations.
    assert!(counts.iter().all(|&c| c.abs_diff(2000) < 210), "{counts:?}");
    assert!(
        ReplayWindow::new(ttt_spec(), 3)
            .sample_batch(&mut SmallRng::seed_from_u64(0), 4, &[], outcome)
            .is_none()
    );
}

/// Plays `moves` (uniformly random, seeded) in `start`; returns the position and the moves.
fn random_position<G: Game>(start: &G, plies: usize, seed: u64) -> (G, Vec<usize>) {
    let mut rng = SmallRng::seed_from_u64(seed);
    let (mut game, mut moves, mut buf) = (start.clone(), Vec::new(), Vec::new());
    for _ in 0..plies {
        let Some(action) = game.random_action(&mut rng, &mut buf) else {
            break;
        };
        game.play(action);
        moves.push(action);
    }
    (game, moves)
}

/// The augmented sample of a real position must equal the sample of the position reached by
/// the symmetric moves: planes, legal mask, and a policy one-hot on a legal move.
fn check_augmentation_against_rules<G: Game>(start: &G, plies: usize) {
    let symmetries = start.symmetries();
    for seed in 0..20 {
        let (position, moves) = random_position(start, plies, seed);
        if position.status().is_over() {
            continue;
        }
        let mut sample = common::sample_of(&position, 0.5, 0);
        let chosen = sample.mask().iter().position(|&m| m).unwrap();
        sample.policy = one_hot(position.num_actions(), chosen);
        // Go's ownership target, here the area of the board as it stands, turns with it.
        if let Some(owners) = position.final_ownership() {
            sample.ownership = owners;
        }
        let mut window = ReplayWindow::new(ChunkSpec::of(start), 1);
        window.extend([sample]);
        for sym in &symmetries {
            let mut image = start.clone();
            for &a in &moves {
                image.play(sym.action(a));
            }
            let mut expected = common::sample_of(&image, 0.5, 0);
            expected.policy = one_hot(image.num_actions(), sym.action(chosen));
            let rng = &mut SmallRng::seed_from_u64(seed);
            let batch = window
                .sample_batch(rng, 1, std::slice::from_ref(sym), outcome)
                .unwrap();
            assert_eq!(
                batch.inputs,
                expected.planes(),
                "{} planes, seed {seed}",
                G::NAME
            );
            assert_eq!(batch.mask, expected.mask(), "{} mask, seed {seed}", G::NAME);
            assert_eq!(
                batch.policy,
                expected.policy,
                "{} policy, seed {seed}",
                G::NAME
            );
            if let Some(owners) = image.final_ownership() {
                let want: Vec<f32> = owners.iter().map(|&o| f32::from(o)).collect();
                assert_eq!(batch.ownership, want, "{} ownership, seed {seed}", G::NAME);
            }
        }
    }
}

fn one_hot(n: usize, at: usize) -> Vec<f32> {
    (0..n).map(|i| f32::from(u8::from(i == at))).collect()
}

#[test]
fn augmentation_matches_the_rules_of_every_game() {
    check_augmentation_against_rules(&TicTacToe::default(), 4);
    check_augmentation_against_rules(&Connect4::default(), 9);
    check_augmentation_against_rules(&Go::new(GoConfig::with_size(5)), 12);
}

#[test]
fn augmentation_keeps_a_marked_cell_and_its_policy_together() {
    // One plane marks a single cell; the policy is one-hot on that cell's action.
    let (n, actions) = (5, 26);
    let spec = ChunkSpec {
        game: "go".into(),
        shape: rzero_engine::Shape {
            planes: 2,
            height: n,
            width: n,
        },
        num_actions: actions,
    };
    let symmetries = Symmetry::dihedral(n, actions);
    let mut images = std::collections::BTreeSet::new();
    for cell in [0, 3, 7, 12] {
        let mut planes = vec![0.0; 2 * n * n];
        planes[cell] = 1.0;
        let mut mask = vec![true; actions];
        mask[cell] = false; // an odd mask, to see it move too
        let sample = Sample::new(&planes, &mask, one_hot(actions, cell), 1.0, 0.0, 0, 0);
        let mut window = ReplayWindow::new(spec.clone(), 1);
        window.extend([sample]);
        let rng = &mut SmallRng::seed_from_u64(cell as u64);
        let batch = window.sample_batch(rng, 64, &symmetries, outcome).unwrap();
        for i in 0..64 {
            let plane = &batch.inputs[i * 2 * n * n..i * 2 * n * n + n * n];
            let marked = plane.iter().position(|&x| x == 1.0).unwrap();
            let policy = &batch.policy[i * actions..(i + 1) * actions];
            let mask = &batch.mask[i * actions..(i + 1) * actions];
            assert_eq!(policy.iter().position(|&p| p == 1.0), Some(marked));
            assert_eq!(mask.iter().position(|&m| !m), Some(marked));
            assert_eq!(policy[n * n], 0.0, "pass stays pass");
            images.insert((cell, marked));
        }
    }
    // A corner has 4 images, an edge cell 8 (7 = b2 has 4), the centre 1; 64 draws see them all.
    assert_eq!(images.len(), 4 + 8 + 4 + 1);
}

/// Bytes per sample of a chunk of `games` random games, and what raw f32 planes would need.
fn bytes_per_sample<G: Game>(start: &G, games: usize) -> (f64, usize) {
    let dir = common::tempdir();
    let samples = common::random_samples(start, games, 1);
    let path = dir.path().join("chunk.bin");
    let bytes = write_chunk(&path, &ChunkSpec::of(start), 0, &samples).unwrap();
    let raw = (start.shape().len() + 2 * start.num_actions()) * 4;
    (bytes as f64 / samples.len() as f64, raw)
}

#[test]
fn packed_samples_are_small() {
    let sizes = [
        ("tictactoe", bytes_per_sample(&TicTacToe::default(), 50)),
        ("connect4", bytes_per_sample(&Connect4::default(), 10)),
        ("go 9x9", bytes_per_sample(&Go::new(GoConfig::default()), 1)),
    ];
    for (name, (packed, raw)) in sizes {
        // Run with --nocapture for the report's figures.
        println!("{name}: {packed:.0} bytes per sample; f32 planes and mask would take {raw}");
        assert!(packed < raw as f64 / 2.0, "{name}: {packed} vs {raw}");
    }
}
