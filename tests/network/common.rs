//! Helpers shared by the network tests.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::Game;
use rzero_engine::network::{Batch, NetConfig};

/// `count` ongoing positions reached by random play from the start, seeded.
pub fn random_positions<G: Game>(start: &G, count: usize, seed: u64) -> Vec<G> {
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut buf = Vec::new();
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let mut game = start.clone();
        let plies = rng.random_range(0..12);
        for _ in 0..plies {
            match game.random_action(&mut rng, &mut buf) {
                Some(a) => game.play(a),
                None => break,
            }
            if game.status().is_over() {
                break;
            }
        }
        if !game.status().is_over() {
            out.push(game);
        }
    }
    out
}

/// Encodes `positions` with uniform policy targets over the legal moves and value targets.
pub fn batch_of<G: Game>(positions: &[G], values: &[f32], config: &NetConfig) -> Batch {
    let (len, a) = (config.input.len(), config.num_actions);
    let mut batch = Batch {
        inputs: vec![0.0; positions.len() * len],
        policy: vec![0.0; positions.len() * a],
        value: values.to_vec(),
        mask: vec![false; positions.len() * a],
        ..Batch::default()
    };
    let mut legal = Vec::new();
    for (i, pos) in positions.iter().enumerate() {
        pos.encode(&mut batch.inputs[i * len..(i + 1) * len]);
        pos.legal_actions(&mut legal);
        for &m in &legal {
            batch.policy[i * a + m] = 1.0 / legal.len() as f32;
            batch.mask[i * a + m] = true;
        }
    }
    batch
}

/// Encodes positions into one flat input vector.
pub fn encode_all<G: Game>(positions: &[G], len: usize) -> Vec<f32> {
    let mut out = vec![0.0; positions.len() * len];
    for (pos, dst) in positions.iter().zip(out.chunks_exact_mut(len)) {
        pos.encode(dst);
    }
    out
}

/// A fresh, empty scratch directory for one test, removed when dropped.
pub struct Scratch(pub std::path::PathBuf);

impl Scratch {
    /// Creates it, named after the test.
    pub fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("rzero-net-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// A path inside it.
    pub fn join(&self, name: &str) -> std::path::PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
