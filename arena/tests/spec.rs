//! Player spec parsing: the grammar, defaults and one-line errors.

use std::time::Duration;

use rzero_arena::spec::{Kind, NetSearch, PlayerSpec, split_command};
use rzero_engine::network::SymmetryUse;

fn parse(text: &str) -> PlayerSpec {
    text.parse().unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn error(text: &str) -> String {
    let e = text.parse::<PlayerSpec>().expect_err(text).to_string();
    assert!(!e.contains('\n'), "one line: {e}");
    e
}

#[test]
fn simple_players_and_options() {
    assert_eq!(parse("random").kind, Kind::Random);
    assert_eq!(parse("solver:seed=4").seed, Some(4));
    assert_eq!(parse("human").kind, Kind::Human);
    let m = parse("mcts:sims=200,c=1.5,rollouts=3,seed=9");
    assert_eq!(
        m.kind,
        Kind::Mcts {
            sims: Some(200),
            c: 1.5,
            rollouts: 3
        }
    );
    assert_eq!((m.seed, m.time, m.resign), (Some(9), None, None));
    assert_eq!(parse("mcts:resign=0.05").resign, Some(0.05));
    assert!(error("mcts:resign=0.5").contains("resign=0.5 is not a win rate between 0 and 0.5"));
    assert_eq!(
        parse("mcts:time=0.25").time,
        Some(Duration::from_millis(250))
    );
    assert_eq!(
        parse("mcts").kind,
        Kind::Mcts {
            sims: None,
            c: 2.0,
            rollouts: 1
        }
    );
    assert_eq!(parse("  mcts:sims=5 ").text, "mcts:sims=5");
}

#[test]
fn network_players_take_a_path_and_options() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().display().to_string();
    let az = parse(&format!(
        "az:{path}:sims=0,search=gumbel,batch=1,sym=average"
    ));
    assert_eq!(
        az.kind,
        Kind::Az {
            path: dir.path().to_path_buf(),
            sims: Some(0),
            search: NetSearch::Gumbel,
            batch: 1,
            c: None,
            fpu: None,
            sym: SymmetryUse::Average,
        }
    );
    let tuned = parse(&format!("az:{path}:c=2.5,fpu=0"));
    assert!(matches!(
        tuned.kind,
        Kind::Az {
            c: Some(2.5),
            fpu: Some(0.0),
            ..
        }
    ));
    assert!(error(&format!("az:{path}:search=gumbel,c=2")).contains("not search=gumbel"));
    let bare = parse(&format!("az:{path}"));
    assert!(matches!(
        bare.kind,
        Kind::Az {
            sims: None,
            search: NetSearch::Puct,
            batch: 8,
            sym: SymmetryUse::Identity,
            ..
        }
    ));
    assert!(error(&format!("az:{path}:sym=all")).contains("not none, random or average"));
    assert!(error(&format!("az:{path}:batch=0")).contains("batch must be at least 1"));
    assert!(error("az:").contains("missing checkpoint path"));
    assert!(error("az:/no/such/dir:sims=3").contains("does not exist"));
}

#[test]
fn gtp_players_keep_their_command_line() {
    let g = parse("gtp:/usr/games/gnugo --mode gtp --level 10 --chinese-rules");
    let want: Vec<String> = [
        "/usr/games/gnugo",
        "--mode",
        "gtp",
        "--level",
        "10",
        "--chinese-rules",
    ]
    .map(String::from)
    .to_vec();
    assert_eq!(g.kind, Kind::Gtp { command: want });
    let timed = parse("gtp:time=2:prog --x=1");
    assert_eq!(timed.time, Some(Duration::from_secs(2)));
    assert_eq!(
        timed.kind,
        Kind::Gtp {
            command: vec!["prog".into(), "--x=1".into()]
        }
    );
    assert_eq!(
        split_command(r#"a "b c" 'd e'f"#).unwrap(),
        vec!["a", "b c", "d ef"]
    );
    assert!(error("gtp:").contains("missing command line"));
    assert!(error("gtp:prog 'open").contains("unclosed"));
}

#[test]
fn malformed_specs_say_what_is_wrong() {
    let cases = [
        ("foo", "unknown player 'foo'"),
        ("mcts:sims=abc", "sims=abc is not a whole number"),
        ("mcts:sims=0", "sims must be at least 1"),
        (
            "mcts:bogus=1",
            "unknown option 'bogus' (mcts takes sims, c, rollouts, time, seed, resign)",
        ),
        ("mcts:sims", "option 'sims' needs a value"),
        ("mcts:sims=1,sims=2", "option 'sims' is given twice"),
        ("mcts:c=-1", "c=-1 is not a number >= 0"),
        (
            "random:time=0",
            "time=0 is not a positive number of seconds",
        ),
        (
            "random:sims=3",
            "unknown option 'sims' (random takes time, seed)",
        ),
        ("human:seed=1", "human takes no options"),
        ("gtp:seed=1:prog", "unknown option 'seed' (gtp takes time)"),
    ];
    for (spec, want) in cases {
        let e = error(spec);
        assert!(e.starts_with(&format!("bad player '{spec}': ")), "{e}");
        assert!(e.contains(want), "{spec}: {e}");
    }
}
