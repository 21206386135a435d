//! Maximum-likelihood Elo against published and closed-form answers.

use crate::common::{laskos, pair};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_arena::statistics::elo::{EloError, EloOptions, expected_score, fit_ratings};

/// Elo per natural logit.
const K: f64 = 400.0 / std::f64::consts::LN_10;

fn anchored(name: &str) -> EloOptions {
    EloOptions {
        anchor: Some(name.into()),
        ..EloOptions::default()
    }
}

#[test]
fn laskos_three_engines_match_the_exact_maximum_likelihood() {
    // The file's header: with Strelka at 0, Houdini +190.85 and Komodo -190.85 (75% and 90%
    // scores are exactly 400*log10(3) and 400*log10(9) apart).
    let r = fit_ratings(&laskos(), &anchored("Strelka")).unwrap();
    assert!(!r.prior_applied());
    let elo = |n: &str| r.get(n).unwrap().elo;
    assert!(
        (elo("Houdini") - 190.85).abs() < 0.5,
        "Houdini {}",
        elo("Houdini")
    );
    assert!(
        (elo("Komodo") + 190.85).abs() < 0.5,
        "Komodo {}",
        elo("Komodo")
    );
    assert_eq!(elo("Strelka"), 0.0);
    assert!((elo("Houdini") - 400.0 * 3f64.log10()).abs() < 1e-6);
}

#[test]
fn default_anchor_is_the_first_player_listed() {
    let r = fit_ratings(&laskos(), &EloOptions::default()).unwrap();
    assert_eq!(r.players()[r.anchor()].name, "Houdini");
    assert!((r.get("Komodo").unwrap().elo + 400.0 * 9f64.log10()).abs() < 1e-6);
}

#[test]
fn laskos_intervals_match_the_hand_computed_fisher_information() {
    // Strelka fixed; free Houdini (H) and Komodo (K). Each pairing adds n p (1-p) to the
    // information: H-K 30*0.9*0.1 = 2.7, H-S and S-K 30*0.75*0.25 = 5.625. So
    // I = [[8.325, -2.7], [-2.7, 8.325]] and var(H) = 8.325 / (8.325^2 - 2.7^2) logit^2.
    let var_h = 8.325 / (8.325f64.powi(2) - 2.7f64.powi(2));
    let want = 1.959_964 * K * var_h.sqrt();
    let r = fit_ratings(&laskos(), &anchored("Strelka")).unwrap();
    for name in ["Houdini", "Komodo"] {
        let got = r.get(name).unwrap().ci95;
        assert!((got - want).abs() < 1e-3, "{name} +-{got}, want {want}");
    }
    assert_eq!(r.get("Strelka").unwrap().ci95, 0.0);
}

#[test]
fn two_players_at_75_percent_are_400_log10_3_apart() {
    // 60 wins, 30 draws, 10 losses = 75 points of 100. Binomial Fisher information is
    // n p (1-p) = 18.75 per logit^2, so the interval is 1.96 * K / sqrt(18.75).
    let r = fit_ratings(&[pair("a", "b", 60, 30, 10)], &anchored("b")).unwrap();
    let a = r.get("a").unwrap();
    assert!((a.elo - 400.0 * 3f64.log10()).abs() < 1e-6, "{}", a.elo);
    assert!(
        (a.ci95 - 1.959_964 * K / 18.75f64.sqrt()).abs() < 1e-3,
        "{}",
        a.ci95
    );
    assert_eq!((a.games(), a.score()), (100, 0.75));
}

#[test]
fn intervals_shrink_as_games_grow() {
    // Four times the games, same scores: same ratings, information x4, intervals halved.
    let four: Vec<_> = laskos()
        .into_iter()
        .map(|p| pair(&p.a, &p.b, 4 * p.a_wins, 4 * p.draws, 4 * p.a_losses))
        .collect();
    let one = fit_ratings(&laskos(), &anchored("Strelka")).unwrap();
    let four = fit_ratings(&four, &anchored("Strelka")).unwrap();
    for (p1, p4) in one.players().iter().zip(four.players()) {
        assert!((p1.elo - p4.elo).abs() < 1e-6);
        if p1.ci95 > 0.0 {
            assert!(
                (p4.ci95 / p1.ci95 - 0.5).abs() < 1e-9,
                "{} {}",
                p1.ci95,
                p4.ci95
            );
        }
    }
}

#[test]
fn equal_records_have_los_one_half() {
    let results = [
        pair("x", "a", 3, 2, 5),
        pair("x", "b", 3, 2, 5),
        pair("a", "b", 4, 2, 4),
    ];
    let r = fit_ratings(&results, &EloOptions::default()).unwrap();
    let (a, b) = (1, 2);
    assert!((r.players()[a].elo - r.players()[b].elo).abs() < 1e-9);
    assert!((r.los(a, b) - 0.5).abs() < 1e-12);
    // And on Laskos: Houdini is very likely above Strelka, LOS(i,j) + LOS(j,i) = 1.
    let l = fit_ratings(&laskos(), &anchored("Strelka")).unwrap();
    let (h, s) = (0, 2);
    assert!(l.los(h, s) > 0.99, "{}", l.los(h, s));
    assert!((l.los(h, s) + l.los(s, h) - 1.0).abs() < 1e-12);
}

#[test]
fn fitted_ratings_solve_the_likelihood_equations() {
    // At the maximum every player's expected score equals its actual score.
    let mut rng = SmallRng::seed_from_u64(7);
    let truth = [0.0, 120.0, -80.0, 300.0, 40.0];
    let mut results = Vec::new();
    for i in 0..truth.len() {
        for j in i + 1..truth.len() {
            let p = expected_score(truth[i] - truth[j]);
            let mut wdl = [0u64; 3];
            for _ in 0..40 {
                let u: f64 = rng.random();
                wdl[if u < p - 0.1 {
                    0
                } else if u < p + 0.1 {
                    1
                } else {
                    2
                }] += 1;
            }
            results.push(pair(
                &format!("p{i}"),
                &format!("p{j}"),
                wdl[0],
                wdl[1],
                wdl[2],
            ));
        }
    }
    let r = fit_ratings(&results, &EloOptions::default()).unwrap();
    assert!(!r.prior_applied());
    let elo = |n: &str| r.get(n).unwrap().elo;
    for (k, player) in r.players().iter().enumerate() {
        let mut expected = 0.0;
        for p in results
            .iter()
            .filter(|p| p.a == player.name || p.b == player.name)
        {
            let games = (p.a_wins + p.draws + p.a_losses) as f64;
            let e = games * expected_score(elo(&p.a) - elo(&p.b));
            expected += if p.a == player.name { e } else { games - e };
        }
        let actual = player.score() * player.games() as f64;
        assert!(
            (expected - actual).abs() < 1e-6,
            "player {k}: {expected} vs {actual}"
        );
    }
}

#[test]
fn a_perfect_score_gets_the_virtual_draw_prior() {
    // a won all 10; b gets one virtual draw against the anchor a: 0.5 of 11 points.
    let r = fit_ratings(&[pair("a", "b", 10, 0, 0)], &EloOptions::default()).unwrap();
    assert!(r.prior_applied());
    let b = r.get("b").unwrap();
    assert!(
        (b.elo - 400.0 * (0.5f64 / 10.5).log10()).abs() < 1e-6,
        "{}",
        b.elo
    );
    assert_eq!((b.games(), b.losses), (10, 10));
    // Two groups that never met are bounded by the prior too.
    let split = [pair("a", "b", 3, 1, 2), pair("c", "d", 2, 2, 2)];
    assert!(
        fit_ratings(&split, &EloOptions::default())
            .unwrap()
            .prior_applied()
    );
}

#[test]
fn bad_input_is_an_error() {
    let no_prior = EloOptions {
        prior_draws: 0.0,
        ..EloOptions::default()
    };
    let cases = [
        (
            fit_ratings(&[pair("a", "b", 10, 0, 0)], &no_prior),
            EloError::Unbounded,
        ),
        (fit_ratings(&[], &EloOptions::default()), EloError::NoGames),
        (
            fit_ratings(&[pair("a", "a", 1, 0, 0)], &EloOptions::default()),
            EloError::SelfPairing("a".into()),
        ),
        (
            fit_ratings(&laskos(), &anchored("Stockfish")),
            EloError::UnknownAnchor("Stockfish".into()),
        ),
        (
            fit_ratings(
                &[pair("a", "b", 1, 0, 1), pair("a", "c", 0, 0, 0)],
                &EloOptions::default(),
            ),
            EloError::PlayerWithoutGames("c".into()),
        ),
    ];
    for (got, want) in cases {
        assert_eq!(got.unwrap_err(), want);
    }
    let bad_csv = rzero_arena::statistics::elo::parse_pairwise_csv("a,b,1,2\n").unwrap_err();
    assert!(
        matches!(bad_csv, EloError::Csv { line: 1, .. }),
        "{bad_csv}"
    );
}
