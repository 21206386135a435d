//! Pondering (`play --gtp --ponder`): after its move the engine searches the position the
//! opponent faces, and keeps the tree, so its next search starts with more visits than without
//! pondering (counted from the `kata-genmove_analyze` lines of two seeded runs that differ only
//! in pondering); a command arriving while it ponders is answered at once.

use std::time::{Duration, Instant};

use crate::support::session::Session;

/// The root's visits and the best move's expected line in the last `info` line of a
/// `kata-genmove_analyze` response.
fn last_info(response: &[String]) -> (u64, Vec<String>) {
    let line = response
        .iter()
        .rev()
        .find(|l| l.starts_with("info "))
        .expect("an info line");
    let mut visits = 0;
    let mut best_pv = None;
    for entry in line.split("info ").filter(|e| !e.is_empty()) {
        let words: Vec<&str> = entry.split_whitespace().collect();
        let at = |key: &str| words.iter().position(|w| *w == key).unwrap();
        visits += words[at("visits") + 1].parse::<u64>().unwrap();
        let pv: Vec<String> = words[at("pv") + 1..]
            .iter()
            .map(|w| w.to_string())
            .collect();
        best_pv.get_or_insert(pv);
    }
    (visits, best_pv.unwrap())
}

/// Black's second search (its root visits) after Black's first move and White's expected
/// reply, with a pause between them in which a pondering engine searches.
fn second_search_visits(ponder: bool) -> u64 {
    let mut args = vec![
        "--game",
        "go",
        "--size",
        "7",
        "--player",
        "mcts:sims=300,seed=5",
    ];
    if ponder {
        args.push("--ponder");
    }
    let mut session = Session::start(&args);
    let first = session.ask("kata-genmove_analyze b 0");
    let (_, pv) = last_info(&first);
    assert!(pv.len() >= 2, "{first:?}");
    std::thread::sleep(Duration::from_secs(2));
    assert_eq!(session.ask(&format!("play w {}", pv[1])), ["= "]);
    let second = session.ask("kata-genmove_analyze b 0");
    assert!(second.last().unwrap().starts_with("play "), "{second:?}");
    last_info(&second).0
}

#[test]
fn pondering_grows_the_tree_the_next_move_starts_from() {
    let plain = second_search_visits(false);
    let pondered = second_search_visits(true);
    // Without pondering the tree holds this search's 300 simulations and what the first search
    // left below White's reply; pondering adds at least a batch on White's time.
    assert!(plain >= 300, "{plain}");
    assert!(pondered > plain, "pondered {pondered}, plain {plain}");
}

#[test]
fn a_command_stops_the_ponder_search_at_once() {
    // A budget far beyond a test's time: only the next command can end the ponder search.
    let spec = "mcts:sims=100000000,seed=2";
    let mut session =
        Session::start(&["--game", "go", "--size", "7", "--player", spec, "--ponder"]);
    assert_eq!(session.ask("time_settings 0 1 1"), ["= "]);
    let reply = session.ask("genmove b");
    assert!(reply[0].starts_with("= "), "{reply:?}");
    std::thread::sleep(Duration::from_secs(1));
    let asked = Instant::now();
    assert_eq!(session.ask("name"), ["= rzero"]);
    assert!(
        asked.elapsed() < Duration::from_secs(10),
        "{:?}",
        asked.elapsed()
    );
    // The game goes on as usual after it.
    assert_eq!(session.ask("play w D4"), ["= "]);
    let reply = session.ask("genmove b");
    assert!(reply[0].starts_with("= "), "{reply:?}");
}
