//! The `arena` binary: live tables equal `arena ratings`, network players from checkpoints and
//! run directories, the ladder, reviews of played games, and one-line errors for bad specs and
//! flags.

use crate::support::{
    arena, assert_contains, checkpoint, fake_run, match_options, play, stderr, stdout,
};
use rzero_arena::formats::ratings::ratings_table;
use rzero_arena::matches::{read_records, run_match};
use rzero_games::tictactoe::TicTacToe;

/// The table part of `arena`'s output: everything after the `match ...` line.
fn table_of(text: &str) -> String {
    text.lines()
        .skip_while(|l| !l.starts_with("Rank"))
        .take_while(|l| !l.starts_with("SPRT"))
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn ratings_command_prints_the_live_table() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("live.jsonl");
    let out = out.to_str().unwrap();
    let players = ["--players", "solver", "mcts:sims=100", "random"];
    let mut args = vec!["--game", "tictactoe", "--games", "8", "--concurrency", "2"];
    args.extend(players);
    args.extend(["--out", out]);
    let live = arena(&args);
    assert!(live.status.success(), "{}", stderr(&live));
    let live_table = table_of(&stdout(&live));
    assert!(
        live_table.contains("Elo relative to solver"),
        "{live_table}"
    );
    let rated = arena(&["ratings", out]);
    assert!(rated.status.success(), "{}", stderr(&rated));
    assert_eq!(stdout(&rated), live_table);
    let records = read_records(out.as_ref()).unwrap();
    assert_eq!(ratings_table(&records, None).unwrap(), live_table);
    // The solver never loses: its W/D/L ends in /0.
    let solver = live_table.lines().find(|l| l.contains(" solver ")).unwrap();
    assert!(
        solver.split_whitespace().any(|c| c.ends_with("/0")),
        "{solver}"
    );
    let anchored = stdout(&arena(&["ratings", out, "--anchor", "random"]));
    assert!(anchored.contains("Elo relative to random"), "{anchored}");
    // `arena match` is what the flags alone run: it finds every game already played.
    let resumed = arena(&[&["match"][..], &args].concat());
    let text = stdout(&resumed);
    assert!(text.contains(": 0 games played, 24 already in"), "{text}");
}

#[test]
fn review_finds_the_random_players_mistakes_and_none_of_the_solvers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("games.jsonl");
    let out = out.to_str().unwrap();
    let args = [
        "--game",
        "tictactoe",
        "--games",
        "8",
        "--openings",
        "2",
        "--players",
        "solver",
        "random",
    ];
    let played = arena(&[&args[..], &["--out", out]].concat());
    assert!(played.status.success(), "{}", stderr(&played));
    let reviewed = arena(&["review", out, "--top", "3"]);
    assert!(reviewed.status.success(), "{}", stderr(&reviewed));
    let text = stdout(&reviewed);
    let row = |name: &str| -> Vec<String> {
        let line = text.lines().find(|l| l.starts_with(name)).unwrap();
        line.split_whitespace().map(String::from).collect()
    };
    // Player, games, lost, thrown, judged, mistakes: the solver never errs (a random opening
    // may lose it a game, never by its own move); the opening plies are not judged.
    let solver = row("solver");
    assert_eq!(
        [&solver[1], &solver[3], &solver[5]],
        ["8", "0", "0"],
        "{text}"
    );
    let records = read_records(out.as_ref()).unwrap();
    let played: usize = records.iter().map(|r| r.moves.len() - 2).sum();
    let judged: usize = [&solver[4], &row("random")[4]]
        .iter()
        .map(|n| n.parse::<usize>().unwrap())
        .sum();
    assert_eq!(judged, played, "{text}");
    assert!(row("random")[5].parse::<usize>().unwrap() > 0, "{text}");
    assert!(text.contains("Most repeated mistakes"), "{text}");
    // By opening: the solver wins every won opening and loses no drawn one.
    let split = arena(&["review", out, "--by-opening"]);
    assert!(split.status.success(), "{}", stderr(&split));
    let text = stdout(&split);
    let line = text.lines().rfind(|l| l.starts_with("solver")).unwrap();
    let cells: Vec<&str> = line.split_whitespace().collect();
    let games: usize = [1, 3, 5]
        .map(|i| cells[i].parse::<usize>().unwrap())
        .iter()
        .sum();
    assert_eq!(games, 8, "{text}");
    assert!(["100.0%", "-"].contains(&cells[2]), "{text}");
    let drawn = cells[4].trim_end_matches('%').parse::<f64>();
    assert!(drawn.map_or(cells[4] == "-", |d| d >= 50.0), "{text}");
    for (args, want) in [
        (vec!["review", "/no/such.jsonl"], "/no/such.jsonl"),
        (vec!["review", out, "--from-ply", "0"], "--from-ply"),
    ] {
        assert_one_line_error(&arena(&args), "arena", want);
    }
}

#[test]
fn network_players_load_checkpoints_and_run_directories() {
    let dir = tempfile::tempdir().unwrap();
    let game = TicTacToe::default();
    let ckpt = dir.path().join("ckpt");
    checkpoint(&game, &ckpt, 1, 0);
    let run = fake_run(&game, &dir.path().join("run"), &[0, 3]);
    let raw = format!("az:{}:sims=0", ckpt.display());
    let searched = format!("az:{}:sims=16,search=gumbel", run.display());
    let puct = format!("az:{}:sims=16,seed=2", ckpt.display());
    let out = dir.path().join("az.jsonl");
    let options = match_options(&[&raw, &searched, &puct, "random"], 2, &out);
    let report = run_match(&game, &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(report.records.len(), 12);
    // A checkpoint for another game is refused in one line.
    let out = dir.path().join("c4.jsonl");
    let spec = format!("az:{}", ckpt.display());
    let args = ["--game", "connect4", "--players", &spec, "random", "--out"];
    let result = arena(&[&args[..], &[out.to_str().unwrap()]].concat());
    let err = stderr(&result);
    assert!(!result.status.success());
    assert!(err.contains("is for tictactoe, not connect4"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn ladder_rates_checkpoints_and_charts_them() {
    let dir = tempfile::tempdir().unwrap();
    let iterations = [0, 5, 10, 15];
    let run = fake_run(&TicTacToe::default(), dir.path(), &iterations);
    for it in iterations {
        let metrics = rzero_engine::run::metrics::IterationMetrics {
            iteration: it,
            core_hours: 0.1 * (it + 1) as f64,
            ..Default::default()
        };
        rzero_engine::run::metrics::append(&run.join("metrics.jsonl"), &metrics).unwrap();
    }
    let run_arg = run.to_str().unwrap();
    // Every second checkpoint and the latest: iterations 0, 10 and 15, in two neighbour
    // pairings and three against `random`.
    let args = [
        "ladder", run_arg, "--games", "2", "--sims", "8", "--refs", "random", "--every", "2",
    ];
    let result = arena(&args);
    let text = stdout(&result);
    assert!(result.status.success(), "{}", stderr(&result));
    assert_contains(
        &text,
        &[
            "ladder: 10 games played",
            "iter-000000:sims=8 (fixed at 0)",
            "iter-000010:sims=8",
            "iter-000015:sims=8",
        ],
    );
    assert!(!text.contains("iter-000005"), "{text}");
    assert!(run.join("plots/ladder/strength.png").is_file(), "{text}");
    assert!(run.join("ladder.jsonl").is_file());
    let again = stdout(&arena(&args));
    assert!(again.contains("0 games played, 10 already"), "{again}");
}

#[test]
fn curve_scores_each_checkpoint_raw_and_searched_and_charts_them() {
    let dir = tempfile::tempdir().unwrap();
    let run = fake_run(&TicTacToe::default(), dir.path(), &[0, 5]);
    let run_arg = run.to_str().unwrap();
    let result = arena(&["curve", run_arg, "--sims", "4"]);
    let text = stdout(&result);
    assert!(result.status.success(), "{}", stderr(&result));
    // A header, then raw and searched rows for both checkpoints.
    let rows: Vec<&str> = text
        .lines()
        .take_while(|l| !l.starts_with("csv:"))
        .collect();
    assert_eq!(rows.len(), 5, "{text}");
    assert!(
        rows[1].trim_start().starts_with('0') && rows[1].contains("raw"),
        "{text}"
    );
    assert!(
        rows[4].trim_start().starts_with('5') && rows[4].contains("sims=4"),
        "{text}"
    );
    let csv = std::fs::read_to_string(run.join("accuracy.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.lines().skip(1).all(|l| l.contains(",4520,")), "{csv}");
    for chart in ["raw.png", "search.png"] {
        assert!(run.join("plots/accuracy").join(chart).is_file(), "{text}");
    }
    // A folder without checkpoints is refused in one line.
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(empty.join("checkpoints")).unwrap();
    std::fs::write(empty.join("state.json"), "{}\n").unwrap();
    let result = arena(&["curve", empty.to_str().unwrap()]);
    assert!(!result.status.success());
    assert_eq!(stderr(&result).lines().count(), 1, "{}", stderr(&result));
}

#[test]
fn bad_specs_and_flags_fail_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.jsonl");
    let out = out.to_str().unwrap();
    let base = ["--game", "tictactoe", "--out", out, "--players"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["foo", "random"], "unknown player 'foo'"),
        (
            vec!["mcts:sims=abc", "random"],
            "sims=abc is not a whole number",
        ),
        (vec!["mcts:bogus=1", "random"], "unknown option 'bogus'"),
        (vec!["az:/no/such/ckpt", "random"], "does not exist"),
        (
            vec!["random", "gtp:/no/such/engine"],
            "cannot start GTP engine",
        ),
        (vec!["random"], "--players"),
    ];
    for (players, want) in cases {
        let result = arena(&[&base[..], &players].concat());
        assert_one_line_error(&result, "arena", want);
    }
    let flags: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "--game",
                "chess",
                "--players",
                "random",
                "random",
                "--out",
                out,
            ],
            "unknown game",
        ),
        (
            vec![
                "--game",
                "go",
                "--size",
                "1",
                "--players",
                "random",
                "random",
                "--out",
                out,
            ],
            "size 1",
        ),
        (
            vec![
                "--game",
                "tictactoe",
                "--komi",
                "5",
                "--players",
                "a",
                "b",
                "--out",
                out,
            ],
            "no komi",
        ),
        (
            vec![
                "--game",
                "go",
                "--players",
                "solver",
                "random",
                "--out",
                out,
            ],
            "no solver for Go",
        ),
        (
            vec!["--game", "tictactoe", "--players", "random", "random"],
            "--out",
        ),
        (vec!["--bogus"], "--bogus"),
        (
            vec![
                "--game",
                "tictactoe",
                "--players",
                "random",
                "solver",
                "--sprt",
                "5",
                "--out",
                out,
            ],
            "--sprt 5",
        ),
        (
            vec!["ratings", "/no/such/file.jsonl"],
            "/no/such/file.jsonl",
        ),
    ];
    for (args, want) in flags {
        assert_one_line_error(&arena(&args), "arena", want);
    }
    let play_cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--game", "chess"], "unknown game"),
        (vec!["--player", "mcts:sims=-1"], "sims=-1"),
        (vec!["--player", "human"], "the engine must be a program"),
        (vec!["--color", "blue"], "blue"),
        (
            vec!["--game", "go", "--player", "solver"],
            "no solver for Go",
        ),
    ];
    for (args, want) in play_cases {
        assert_one_line_error(&play(&args, ""), "play", want);
    }
}

fn assert_one_line_error(result: &std::process::Output, program: &str, want: &str) {
    let err = stderr(result);
    assert!(!result.status.success(), "{want}: should fail");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.starts_with(&format!("{program}: ")), "{err}");
    assert!(err.contains(want), "{want}: {err}");
}

#[test]
fn accuracy_scores_players_on_solved_positions() {
    let result = arena(&[
        "accuracy",
        "tictactoe",
        "--players",
        "solver",
        "random:seed=3",
    ]);
    assert!(result.status.success(), "{}", stderr(&result));
    let text = stdout(&result);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert!(
        lines[0].contains(" 4520/4520 ") && lines[0].contains("100.00%"),
        "{text}"
    );
    assert!(
        lines[1].starts_with("random") && !lines[1].contains("4520/4520"),
        "{text}"
    );
    // Pons' first positions of two sets: the solver keeps every outcome, random does not.
    let sets = "Test_L3_R1,Test_L2_R1";
    let args = ["accuracy", "connect4", "--sets", sets, "--positions", "40"];
    let result = arena(&[&args[..], &["--players", "solver", "random"]].concat());
    assert!(result.status.success(), "{}", stderr(&result));
    let text = stdout(&result);
    assert_eq!(
        text.lines().filter(|l| l.contains("   40/40 ")).count(),
        2,
        "{text}"
    );
    assert!(text.contains("Test_L2_R1 (Middle-Easy)"), "{text}");
    for (args, needle) in [
        (vec!["go"], "unrecognized subcommand 'go'"),
        (
            vec!["tictactoe", "--sets", "Test_L3_R1"],
            "unexpected argument '--sets'",
        ),
        (vec!["connect4", "--sets", "Test_X"], "no Pons set 'Test_X'"),
    ] {
        let result = arena(&[&["accuracy"], &args[..], &["--players", "random"]].concat());
        assert_one_line_error(&result, "arena", needle);
    }
}

#[test]
fn td_tables_play_from_a_file_or_a_run_directory() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("td");
    let mut learner = rzero_engine::td::TdLearner::new(
        rzero_engine::td::ValueTable::new(),
        rzero_engine::td::TdConfig::default(),
        5,
    );
    for _ in 0..300_000 {
        learner.self_play(&TicTacToe::default());
    }
    std::fs::create_dir_all(&run).unwrap();
    learner
        .table
        .save(&run.join("td0.json"), "tictactoe", 300_000)
        .unwrap();
    let out = dir.path().join("td.jsonl");
    let spec = format!("td:{}", run.display());
    let file_spec = format!("td:{}:seed=2", run.join("td0.json").display());
    let options = match_options(&[&spec, &file_spec, "random"], 20, &out);
    let report = run_match(&TicTacToe::default(), &options).unwrap();
    let vs_random = report.records.iter().filter(|r| r.player_b == "random");
    assert!(vs_random.clone().count() == 40 && vs_random.clone().all(|r| r.score_a >= 0.5));
    let out = dir.path().join("x.jsonl");
    let out = out.to_str().unwrap();
    for (game, player, want) in [
        (
            "connect4",
            spec.as_str(),
            "a table for tictactoe, not connect4",
        ),
        ("tictactoe", "td:/nope", "table path /nope does not exist"),
    ] {
        let args = ["--game", game, "--players", player, "random", "--out", out];
        assert_one_line_error(&arena(&args), "arena", want);
    }
}
