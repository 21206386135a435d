//! The SPRT against hand-computed LLRs and on seeded synthetic matches.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_arena::statistics::elo::expected_score;
use rzero_arena::statistics::sprt::{DEFAULT_ERROR_RATE, Sprt, SprtError, SprtStatus};

/// 400 log10(3): the Elo difference of a 75% expected score.
fn elo_75() -> f64 {
    400.0 * 3f64.log10()
}

#[test]
fn bounds_follow_from_the_error_rates() {
    let s = Sprt::new(0.0, 5.0, 0.05, 0.05).unwrap();
    let (lo, hi) = s.bounds();
    // ln(0.05 / 0.95) = -ln 19.
    assert!((lo + 19f64.ln()).abs() < 1e-12 && (hi - 19f64.ln()).abs() < 1e-12);
    let s = Sprt::new(0.0, 5.0, 0.01, 0.1).unwrap();
    assert!((s.bounds().0 - (0.1f64 / 0.99).ln()).abs() < 1e-12);
    assert!((s.bounds().1 - 90f64.ln()).abs() < 1e-12);
}

#[test]
fn trinomial_llr_matches_the_hand_computation() {
    // 6 wins, 2 draws, 2 losses: N = 10, mean = 7/10 = 0.7,
    // var = (6*1 + 2*0.25)/10 - 0.49 = 0.16. s0 = 0.5 (elo0 = 0), s1 = 0.75 (elo1 = 400 log10 3).
    // LLR = 10 * 0.25 * (1.4 - 1.25) / (2 * 0.16) = 0.375 / 0.32 = 1.171875.
    let mut s = Sprt::new(0.0, elo_75(), 0.05, 0.05).unwrap();
    for score in [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.0, 0.0] {
        s.add_game(score).unwrap();
    }
    assert!((s.llr() - 1.171_875).abs() < 1e-9, "{}", s.llr());
    assert_eq!((s.samples(), s.status()), (10, SprtStatus::Continue));
}

#[test]
fn pentanomial_llr_matches_the_hand_computation() {
    // Pairs scoring 0, 0.5, 0.5, 1, 1, 1, 1.5, 1.5, 2, 2 points: per-game scores x = points/2,
    // mean = 5.5/10 = 0.55, E[x^2] = (2*0.0625 + 3*0.25 + 2*0.5625 + 2*1)/10 = 0.4,
    // var = 0.4 - 0.3025 = 0.0975. LLR = 10 * 0.25 * (1.1 - 1.25) / 0.195 = -1.923077.
    let mut s = Sprt::new(0.0, elo_75(), 0.05, 0.05).unwrap();
    for points in [0.0, 0.5, 0.5, 1.0, 1.0, 1.0, 1.5, 1.5, 2.0, 2.0] {
        s.add_pair(points).unwrap();
    }
    assert!((s.llr() + 0.375 / 0.195).abs() < 1e-9, "{}", s.llr());
}

#[test]
fn no_spread_means_no_evidence() {
    let mut s = Sprt::new(0.0, 10.0, 0.05, 0.05).unwrap();
    assert_eq!(s.llr(), 0.0);
    for _ in 0..50 {
        s.add_game(1.0).unwrap();
    }
    assert_eq!((s.llr(), s.status()), (0.0, SprtStatus::Continue));
}

/// One game of a player `elo` stronger, with 30% draws.
fn game(rng: &mut SmallRng, elo: f64) -> f64 {
    let p = expected_score(elo);
    let u: f64 = rng.random();
    if u < p - 0.15 {
        1.0
    } else if u < p + 0.15 {
        0.5
    } else {
        0.0
    }
}

/// Runs a test on games (or pairs) of a player `elo` stronger until it decides, at most 200 000
/// samples.
fn run(elo: f64, elo0: f64, elo1: f64, pairs: bool, seed: u64) -> (SprtStatus, u64) {
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut s = Sprt::new(elo0, elo1, DEFAULT_ERROR_RATE, DEFAULT_ERROR_RATE).unwrap();
    while s.status() == SprtStatus::Continue && s.samples() < 200_000 {
        if pairs {
            s.add_pair(game(&mut rng, elo) + game(&mut rng, elo))
                .unwrap();
        } else {
            s.add_game(game(&mut rng, elo)).unwrap();
        }
    }
    (s.status(), s.samples())
}

#[test]
fn clear_differences_are_decided_the_right_way() {
    for pairs in [false, true] {
        for seed in 0..5 {
            assert_eq!(run(100.0, 0.0, 20.0, pairs, seed).0, SprtStatus::AcceptH1);
            assert_eq!(run(-100.0, 0.0, 20.0, pairs, seed).0, SprtStatus::AcceptH0);
            assert_eq!(run(0.0, 10.0, 30.0, pairs, seed).0, SprtStatus::AcceptH0);
        }
    }
}

#[test]
fn error_rates_are_near_alpha_and_beta() {
    // At the true elo = elo0, H1 is accepted wrongly about alpha = 5% of the time, and at elo1 H0
    // about beta = 5% (the normal approximation is not exact: 3.75% and 5.25% with these seeds).
    // 400 seeded tests each: allow up to 8%.
    let runs = 400;
    let rate = |elo: f64, wrong: SprtStatus| {
        let n = (0..runs)
            .filter(|&seed| run(elo, 0.0, 20.0, false, seed).0 == wrong)
            .count();
        n as f64 / runs as f64
    };
    let (alpha, beta) = (
        rate(0.0, SprtStatus::AcceptH1),
        rate(20.0, SprtStatus::AcceptH0),
    );
    assert!(alpha < 0.08 && beta < 0.08, "alpha {alpha}, beta {beta}");
}

#[test]
fn bad_input_is_an_error() {
    assert_eq!(
        Sprt::new(5.0, 0.0, 0.05, 0.05).unwrap_err(),
        SprtError::BadHypotheses(5.0, 0.0)
    );
    assert!(Sprt::new(0.0, f64::NAN, 0.05, 0.05).is_err());
    assert_eq!(
        Sprt::new(0.0, 5.0, 0.5, 0.5).unwrap_err(),
        SprtError::BadErrorRates(0.5, 0.5)
    );
    assert_eq!(
        Sprt::new(0.0, 5.0, 0.0, 0.1).unwrap_err(),
        SprtError::BadErrorRates(0.0, 0.1)
    );
    let mut s = Sprt::new(0.0, 5.0, 0.05, 0.05).unwrap();
    assert_eq!(s.add_game(0.7), Err(SprtError::BadGameScore(0.7)));
    assert_eq!(s.add_pair(2.5), Err(SprtError::BadPairPoints(2.5)));
    s.add_game(1.0).unwrap();
    assert_eq!(s.add_pair(1.0), Err(SprtError::MixedSamples));
}
