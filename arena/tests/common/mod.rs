//! Helpers shared by the integration tests.

use rzero_arena::PairResult;
use rzero_arena::statistics::elo::parse_pairwise_csv;

/// The Laskos three-engine results (ground truth in data/elo; see its header comments).
pub fn laskos() -> Vec<PairResult> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/elo/laskos_3engine.csv"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    parse_pairwise_csv(&text).expect("the Laskos file parses")
}

/// A pair result from `a`'s point of view.
pub fn pair(a: &str, b: &str, a_wins: u64, draws: u64, a_losses: u64) -> PairResult {
    PairResult {
        a: a.into(),
        b: b.into(),
        a_wins,
        draws,
        a_losses,
    }
}
