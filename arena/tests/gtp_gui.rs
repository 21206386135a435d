//! GTP as GUIs use it, `play --gtp` run as a process: `lz-analyze` / `kata-analyze` left running
//! while the next command is sent, every output line checked against the grammar Leela Zero and
//! KataGo define (and Lizzie and Sabaki parse): legal vertices, a pv that starts with its move and
//! plays legally, win rates and priors in range, visits best first and growing. Then handicap
//! stones against the GTP specification's table, `kgs-time_settings`, `printsgf`, and a search
//! player passing to win once the opponent has passed.

use std::time::Duration;

use crate::support::session::Session;
use rzero_arena::formats::sgf_read::read_go;
use rzero_engine::Game;
use rzero_games::go::{Go, GoConfig};

/// One `info` entry as read back.
#[derive(Debug)]
struct Info {
    vertex: String,
    visits: u64,
    /// The prior in [0, 1].
    prior: f64,
    /// The score lead in points, where the engine has a score head.
    lead: Option<f64>,
    order: usize,
    pv: Vec<String>,
}

/// One analysis line: its entries, and KataGo's ownership block where there is one.
struct Line {
    entries: Vec<Info>,
    ownership: Option<Vec<f64>>,
}

/// Parses one analysis line against the grammar: `info move V visits N winrate W prior P
/// order K pv V...` repeated (Leela Zero: W and P integers in 0..=10000), KataGo's with
/// `utility U` after visits (floats in [-1, 1] and [0, 1], winrate = (utility + 1) / 2).
/// With a score head `scoreLead S` follows the win rate (KataGo: `scoreMean S scoreLead S`);
/// KataGo's line may end with `ownership` and a float in [-1, 1] per point.
fn parse_line(line: &str, kata: bool) -> Vec<Info> {
    let parsed = parse_full(line, kata);
    assert!(parsed.ownership.is_none(), "{line:?}");
    parsed.entries
}

fn parse_full(line: &str, kata: bool) -> Line {
    let mut entries = Vec::new();
    let words: Vec<&str> = line.split(' ').collect();
    assert!(!words.contains(&""), "doubled or trailing space: {line:?}");
    let (words, ownership) = match words.iter().position(|&w| w == "ownership") {
        Some(at) => {
            assert!(kata, "ownership in Leela Zero's format: {line:?}");
            let owners: Vec<f64> = words[at + 1..]
                .iter()
                .map(|w| w.parse().expect("float ownership"))
                .collect();
            assert!(owners.iter().all(|o| (-1.0..=1.0).contains(o)), "{line:?}");
            (&words[..at], Some(owners))
        }
        None => (&words[..], None),
    };
    let mut rest = words;
    while !rest.is_empty() {
        let (info, tail) = parse_entry(rest, kata, line);
        entries.push(info);
        rest = tail;
    }
    assert!(!entries.is_empty(), "{line:?}");
    Line { entries, ownership }
}

fn parse_entry<'a>(words: &'a [&'a str], kata: bool, line: &str) -> (Info, &'a [&'a str]) {
    let value = |key: &str, at: usize| -> &str {
        assert_eq!(words.get(at).copied(), Some(key), "{line:?}");
        words
            .get(at + 1)
            .copied()
            .unwrap_or_else(|| panic!("{key} without value: {line:?}"))
    };
    assert_eq!(words[0], "info", "{line:?}");
    let mut at = 1;
    let vertex = value("move", at).to_string();
    at += 2;
    let visits: u64 = value("visits", at).parse().expect("integer visits");
    at += 2;
    let utility: Option<f64> = kata.then(|| {
        let u = value("utility", at).parse().expect("float utility");
        at += 2;
        u
    });
    let winrate = value("winrate", at);
    at += 2;
    let mut lead = None;
    if kata && words.get(at) == Some(&"scoreMean") {
        let mean: f64 = value("scoreMean", at).parse().expect("float scoreMean");
        let l: f64 = value("scoreLead", at + 2).parse().expect("float scoreLead");
        assert_eq!(mean, l, "{line:?}");
        lead = Some(l);
        at += 4;
    } else if !kata && words.get(at) == Some(&"scoreLead") {
        lead = Some(value("scoreLead", at).parse().expect("float scoreLead"));
        at += 2;
    }
    let prior = value("prior", at);
    at += 2;
    let (winrate, prior) = if kata {
        (
            winrate.parse().expect("float"),
            prior.parse().expect("float"),
        )
    } else {
        let w: u32 = winrate.parse().expect("integer winrate");
        let p: u32 = prior.parse().expect("integer prior");
        assert!(w <= 10_000 && p <= 10_000, "{line:?}");
        (f64::from(w) / 1e4, f64::from(p) / 1e4)
    };
    assert!(
        (0.0..=1.0).contains(&winrate) && (0.0..=1.0).contains(&prior),
        "{line:?}"
    );
    if let Some(u) = utility {
        assert!((-1.0..=1.0).contains(&u), "{line:?}");
        assert!((winrate - (u + 1.0) / 2.0).abs() < 1e-5, "{line:?}");
    }
    let order: usize = value("order", at).parse().expect("integer order");
    at += 2;
    assert_eq!(words.get(at).copied(), Some("pv"), "{line:?}");
    let end = words[at + 1..]
        .iter()
        .position(|&w| w == "info")
        .map_or(words.len(), |p| at + 1 + p);
    let pv: Vec<String> = words[at + 1..end].iter().map(|w| w.to_string()).collect();
    let info = Info {
        vertex,
        visits,
        prior,
        lead,
        order,
        pv,
    };
    (info, &words[end..])
}

/// Checks one line's moves in `game`: orders 0, 1, ..., visits best first, legal vertices, each
/// pv starting with its move and playable, priors summing to at most 1; returns the visits' sum.
fn check_moves(game: &Go, entries: &[Info]) -> u64 {
    let mut seen = Vec::new();
    for (i, info) in entries.iter().enumerate() {
        assert_eq!(info.order, i);
        if i > 0 {
            assert!(info.visits <= entries[i - 1].visits, "{entries:?}");
        }
        assert!(!seen.contains(&info.vertex), "{} twice", info.vertex);
        seen.push(info.vertex.clone());
        assert_eq!(info.pv.first(), Some(&info.vertex), "{info:?}");
        let mut position = game.clone();
        for vertex in &info.pv {
            let action = position.parse_action(vertex).expect("a vertex");
            assert!(position.is_legal(action), "{vertex} illegal in {info:?}");
            position.play(action);
        }
    }
    // Priors of distinct moves, each rounded: they sum to at most 1.
    let priors: f64 = entries.iter().map(|e| e.prior).sum();
    assert!(priors <= 1.0 + 1e-3 * entries.len() as f64, "{entries:?}");
    entries.iter().map(|e| e.visits).sum()
}

fn go9() -> Go {
    Go::try_new(GoConfig::with_size(9)).unwrap()
}

/// Reads analysis lines of `session` until `count` are in; each is parsed and checked.
fn analysis_lines(session: &Session, game: &Go, count: usize, kata: bool) -> Vec<u64> {
    (0..count)
        .map(|_| check_moves(game, &parse_line(&session.line(), kata)))
        .collect()
}

#[test]
fn lz_analyze_streams_until_the_next_command() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=100000"]);
    assert_eq!(session.ask("1 play b E5"), ["=1 "]);
    let mut game = go9();
    game.play(game.parse_action("E5").unwrap());
    session.send("2 lz-analyze 10");
    assert_eq!(session.line(), "=2 ");
    let sums = analysis_lines(&session, &game, 5, false);
    // The tree only grows while the analysis runs.
    assert!(sums.windows(2).all(|w| w[0] <= w[1]), "{sums:?}");
    assert!(sums[4] > 0);
    session.send("3 name");
    // Lines already under way may come before the blank line that ends the analysis.
    let rest = session.response();
    for line in &rest {
        check_moves(&game, &parse_line(line, false));
    }
    assert_eq!(session.response(), ["=3 rzero"]);
    // The game is as it was: white to move, E5 taken.
    assert_eq!(session.ask("4 play w E5"), ["?4 illegal move"]);
    assert_eq!(session.ask("5 play w D4"), ["=5 "]);
}

#[test]
fn kata_analyze_uses_floats_and_can_analyse_for_the_other_side() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=100000"]);
    // Black is to move; analysing for white reads as a black pass first. With komi -0.5 white
    // cannot simply pass to win, so the root is not proven at once and the search goes on.
    assert_eq!(session.ask("komi -0.5"), ["= "]);
    session.send("kata-analyze w interval 5 ownership true minmoves 3 maxmoves 4");
    assert_eq!(session.line(), "= ");
    let mut game = Go::try_new(GoConfig {
        komi: -0.5,
        ..GoConfig::with_size(9)
    })
    .unwrap();
    game.play(game.pass_action());
    for _ in 0..4 {
        let entries = parse_line(&session.line(), true);
        assert!((3..=4).contains(&entries.len()), "{entries:?}");
        check_moves(&game, &entries);
    }
    session.send("known_command kata-analyze");
    session.response();
    assert_eq!(session.response(), ["= true"]);
    // Nothing was played, not even the pass analysed after.
    assert_eq!(session.ask("undo"), ["? cannot undo"]);
}

#[test]
fn genmove_analyze_reports_then_plays() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=3000"]);
    session.send("7 lz-genmove_analyze b 1");
    assert_eq!(session.line(), "=7 ");
    let game = go9();
    let mut lines = 0;
    let played = loop {
        let line = session.line();
        if let Some(vertex) = line.strip_prefix("play ") {
            break vertex.to_string();
        }
        // The search of one move: at most its 3000 simulations.
        assert!(check_moves(&game, &parse_line(&line, false)) <= 3000);
        lines += 1;
    };
    assert!(lines > 0, "a 3000-simulation search outlasts 10 ms");
    assert_eq!(session.line(), "");
    let action = game.parse_action(&played).unwrap();
    assert!(game.is_legal(action));
    // Exactly the one move was played.
    assert_eq!(session.ask("undo"), ["= "]);
    assert_eq!(session.ask("undo"), ["? cannot undo"]);
    // White's move with black to move: a black pass, then white's move.
    session.send("kata-genmove_analyze w 1");
    assert_eq!(session.line(), "= ");
    loop {
        let line = session.line();
        if line.starts_with("play ") {
            break;
        }
        parse_line(&line, true);
    }
    assert_eq!(session.line(), "");
    assert_eq!(session.ask("undo"), ["= "]);
    assert_eq!(session.ask("undo"), ["? cannot undo"]);
}

#[test]
fn analysis_refuses_what_it_cannot_do() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=200"]);
    assert_eq!(session.ask("1 lz-genmove_analyze 10"), ["?1 invalid color"]);
    assert_eq!(
        session.ask("2 lz-analyze b 10 avoid b D4 1"),
        ["?2 avoid is not supported"]
    );
    assert_eq!(session.ask("3 lz-analyze 10 maxmoves"), ["?3 syntax error"]);
    assert_eq!(
        session.ask("4 kata-analyze 10 ownership maybe"),
        ["?4 syntax error"]
    );
    assert_eq!(
        session.ask("5 lz-analyze 10 frobnicate 1"),
        ["?5 syntax error"]
    );
    let commands = session.ask("list_commands");
    for name in ["lz-analyze", "kata-analyze", "analyze", "genmove_analyze"] {
        assert!(commands.iter().any(|c| c == name), "{commands:?}");
    }
    let mut random = Session::start(&["--game", "go", "--player", "random"]);
    assert_eq!(
        random.ask("6 analyze b 10"),
        ["?6 the player has no search to analyse"]
    );
    // genmove_analyze still plays, without info lines.
    let reply = random.ask("7 genmove_analyze b 10");
    assert_eq!(reply.len(), 2);
    assert_eq!(reply[0], "=7 ");
    assert!(reply[1].starts_with("play "), "{reply:?}");
}

/// Tic-tac-toe's root is soon proven (a draw): the search stops, and the analysis waits for the
/// next command instead of spinning.
#[test]
fn a_proven_root_waits_for_the_next_command() {
    let mut session = Session::start(&["--game", "tictactoe", "--player", "mcts:sims=100000"]);
    session.send("1 lz-analyze 1");
    assert_eq!(session.line(), "=1 ");
    std::thread::sleep(Duration::from_secs(3));
    session.send("2 name");
    let lines = session.response();
    assert!(!lines.is_empty());
    // Once proven, the lines stop: far fewer than one a centisecond for 3 s.
    assert!(lines.len() < 150, "{} lines", lines.len());
    assert_eq!(session.response(), ["=2 rzero"]);
}

#[test]
fn handicap_stones_follow_the_specification() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=50"]);
    assert_eq!(session.ask("1 fixed_handicap 3"), ["=1 C3 G7 C7"]);
    // The stones are black's, white is to move, and the board is no longer empty.
    assert_eq!(session.ask("play w G7"), ["? illegal move"]);
    assert_eq!(session.ask("fixed_handicap 2"), ["? board not empty"]);
    let sgf = session.ask("printsgf");
    assert!(sgf[0].ends_with(";B[cg];W[];B[gc];W[];B[cc])"), "{sgf:?}");
    // One undo per stone (the pass between goes with it) empties the board.
    for _ in 0..3 {
        assert_eq!(session.ask("undo"), ["= "]);
    }
    assert_eq!(session.ask("undo"), ["? cannot undo"]);
    assert_eq!(
        session.ask("fixed_handicap 10"),
        ["? invalid number of stones"]
    );
    assert_eq!(
        session.ask("fixed_handicap 1"),
        ["? invalid number of stones"]
    );
    // The engine may place fewer than asked for: all nine points.
    let free = session.ask("place_free_handicap 12");
    assert_eq!(free, ["= C3 G7 C7 G3 C5 G5 E3 E7 E5"]);
    session.ask("clear_board");
    // A repeated vertex fails the whole list: nothing stays on the board.
    assert_eq!(
        session.ask("set_free_handicap A1 B2 A1"),
        ["? illegal move: A1"]
    );
    assert_eq!(session.ask("set_free_handicap A1 J9"), ["= "]);
    assert_eq!(session.ask("play w A1"), ["? illegal move"]);
    assert_eq!(session.ask("boardsize 8"), ["= "]);
    assert_eq!(
        session.ask("fixed_handicap 5"),
        ["? invalid number of stones"]
    );
    assert_eq!(session.ask("fixed_handicap 4"), ["= C3 F6 C6 F3"]);
    let mut tictactoe = Session::start(&["--game", "tictactoe", "--player", "random"]);
    assert_eq!(tictactoe.ask("known_command fixed_handicap"), ["= false"]);
    assert_eq!(tictactoe.ask("printsgf"), ["? unknown command"]);
}

#[test]
fn kgs_time_settings_gogui_menu_and_sgf_files() {
    let mut session = Session::start(&["--game", "go", "--player", "mcts:sims=50"]);
    for ok in [
        "kgs-time_settings none",
        "kgs-time_settings absolute 60",
        "kgs-time_settings byoyomi 30 5 3",
        "kgs-time_settings canadian 30 60 10",
    ] {
        assert_eq!(session.ask(ok), ["= "], "{ok}");
    }
    for bad in [
        "kgs-time_settings",
        "kgs-time_settings absolute",
        "kgs-time_settings byoyomi 30 5 x",
        "kgs-time_settings fischer 30 5",
        "kgs-time_settings canadian -1 60 10",
    ] {
        assert_eq!(session.ask(bad), ["? syntax error"], "{bad}");
    }
    let menu = session.ask("gogui-analyze_commands");
    assert_eq!(menu[0], "= string/Show board/showboard");
    assert!(menu.contains(&"string/Game as SGF/printsgf".to_string()));
    for command in ["play b E5", "play w C3", "play b pass"] {
        session.ask(command);
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("game.sgf");
    let file = file.to_str().unwrap();
    assert_eq!(session.ask(&format!("printsgf {file}")), ["= "]);
    let written = std::fs::read_to_string(file).unwrap();
    let answered = session.ask("printsgf");
    assert_eq!(
        format!("= {}\n", written.trim_end()),
        format!("{}\n", answered[0])
    );
    assert!(written.starts_with("(;FF[4]GM[1]SZ[9]KM[7.5]"), "{written}");
    assert!(written.contains("RE[?]"), "{written}");
    assert!(
        written.trim_end().ends_with(";B[ee];W[cg];B[])"),
        "{written}"
    );
    let missing = format!("printsgf {}/no/such/dir/x.sgf", dir.path().display());
    assert!(session.ask(&missing)[0].starts_with("? cannot write"));
}

/// Tromp-Taylor area scoring on 5x5: a lone black stone owns the whole empty board. After white's
/// pass, black passes where that wins (komi 0.5: B+24.5) and plays on where it loses (komi 30.5).
#[test]
fn a_search_player_passes_to_win_after_the_opponents_pass() {
    for player in ["mcts:sims=30", "mcts:sims=30,seed=3"] {
        let mut session = Session::start(&["--game", "go", "--size", "5", "--player", player]);
        for command in ["komi 0.5", "play b C3", "play w pass"] {
            assert_eq!(session.ask(command), ["= "], "{command}");
        }
        assert_eq!(session.ask("genmove b"), ["= pass"]);
        assert_eq!(session.ask("final_score"), ["= B+24.5"]);
        for command in ["clear_board", "komi 30.5", "play b C3", "play w pass"] {
            assert_eq!(session.ask(command), ["= "], "{command}");
        }
        let reply = session.ask("genmove b");
        assert_ne!(reply, ["= pass"], "passing loses by 5.5");
    }
}

/// With komi 100.5 on 5x5 black cannot win: with `resign=0.1` it resigns on its third move below
/// that win rate, and never without the option.
#[test]
fn resign_threshold_resigns_after_three_hopeless_moves() {
    for (player, resigns) in [("mcts:sims=40,resign=0.1", true), ("mcts:sims=40", false)] {
        let mut session = Session::start(&["--game", "go", "--size", "5", "--player", player]);
        assert_eq!(session.ask("komi 100.5"), ["= "]);
        let mut replies = Vec::new();
        for _ in 0..3 {
            replies.push(session.ask("genmove b").join(""));
            session.ask("play w pass");
        }
        let resigned: Vec<bool> = replies.iter().map(|r| r == "= resign").collect();
        let want = [false, false, resigns];
        assert_eq!(resigned, want, "{player}: {replies:?}");
    }
}

/// The 9x9 network in training, `arena/models/go9`, with KataGo's ownership and score heads.
const GO9_HEADS: &str = concat!("az:", env!("CARGO_MANIFEST_DIR"), "/models/go9:sims=100000");

/// A GNU Go record in `data/go/sgf`.
fn sgf_record(name: &str) -> String {
    format!("{}/../data/go/sgf/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_network_with_heads_reports_score_leads_and_ownership() {
    let mut session = Session::start(&["--game", "go", "--player", GO9_HEADS]);
    // GNU Go's game to its end but for White's closing pass, which ends the game: that pass's
    // lead is the rules' count of the final board, W+32.5 (GNU Go's own `RE`, no stone dead).
    let file = sgf_record("gnugo_9x9_even.sgf");
    let record = read_go(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let last = record.stones.len();
    assert_eq!(session.ask(&format!("loadsgf {file} {last}")), ["= "]);
    session.send("kata-analyze w interval 5 ownership true minmoves 100");
    assert_eq!(session.line(), "= ");
    let line = parse_full(&session.line(), true);
    let pass = line.entries.iter().find(|e| e.vertex == "pass").unwrap();
    assert_eq!(pass.lead, Some(32.5), "{:?}", line.entries);
    assert!(
        line.entries
            .iter()
            .all(|e| e.lead.is_some_and(f64::is_finite))
    );
    // The ownership block, for White (to move) from the top left, reads the settled board as
    // its area count does on nearly every point.
    let owners = line.ownership.expect("ownership true");
    let mut end = Go::try_new(GoConfig {
        komi: 7.5,
        ..GoConfig::with_size(9)
    })
    .unwrap();
    for stone in &record.stones {
        end.play(end.parse_action(&stone.vertex).unwrap());
    }
    let area = &end.final_ownership().unwrap();
    let white_view = (0..9)
        .rev()
        .flat_map(|row| (0..9).map(move |col| -area[row * 9 + col]));
    let agree = owners
        .iter()
        .zip(white_view)
        .filter(|&(&o, a)| o * f64::from(a) > 0.0)
        .count();
    assert!(agree >= 72, "{agree} of 81 points: {owners:?}");
    session.send("name");
    session.response();
    assert_eq!(session.response(), ["= rzero"]);
    // Leela Zero's format has the lead, never the ownership block.
    assert_eq!(session.ask("clear_board"), ["= "]);
    session.send("lz-analyze 5 ownership true");
    assert_eq!(session.line(), "= ");
    let entries = parse_line(&session.line(), false);
    assert!(entries.iter().all(|e| e.lead.is_some()), "{entries:?}");
    session.send("name");
    session.response();
    assert_eq!(session.response(), ["= rzero"]);
    // Dead stones judged by the ownership head: none on GNU Go's settled board, so
    // `final_score` is GNU Go's.
    let mut judged = Session::start(&[
        "--game",
        "go",
        "--player",
        GO9_HEADS,
        "--dead-stones",
        "ownership",
    ]);
    assert_eq!(judged.ask(&format!("loadsgf {file}")), ["= "]);
    assert_eq!(judged.ask("final_score"), ["= W+32.5"]);
    assert_eq!(judged.ask("final_status_list dead"), ["= "]);
}
