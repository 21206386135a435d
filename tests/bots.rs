//! Bots against each other and against known facts: rollout UCT never loses to the perfect
//! tic-tac-toe player, the exact solver reproduces the counts in data/counts/.
//!
//! `cargo test --release -p rzero --test integration bots::`

use rzero_engine::bot::{Bot, BotError, MctsBot, MinimaxBot, RandomBot};
use rzero_engine::minimax::Minimax;
use rzero_engine::{Game, Player, Status};
use rzero_games::connect4::Connect4;
use rzero_games::go::{Go, GoConfig};
use rzero_games::tictactoe::TicTacToe;

/// The value of `key` in data/counts/tictactoe.txt.
fn known(key: &str) -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/counts/tictactoe.txt");
    let text = std::fs::read_to_string(path).expect("data/counts/tictactoe.txt");
    text.lines()
        .find_map(|line| {
            let mut words = line.split_whitespace();
            (words.next() == Some(key)).then(|| words.next().unwrap().to_string())
        })
        .unwrap_or_else(|| panic!("{key} missing from tictactoe.txt"))
}

/// Plays a game from `start`, `first` moving first; both bots see every move.
fn play<G: Game>(start: G, first: &mut dyn Bot<G>, second: &mut dyn Bot<G>) -> Status {
    let mut game = start;
    first.reset();
    second.reset();
    while !game.status().is_over() {
        let mover: &mut dyn Bot<G> = match game.to_move() {
            Player::First => &mut *first,
            Player::Second => &mut *second,
        };
        let decision = mover.choose(&game).expect("a move");
        assert!(
            game.is_legal(decision.action),
            "{} played illegally",
            mover.name()
        );
        first.observe(&game, decision.action);
        second.observe(&game, decision.action);
        game.play(decision.action);
    }
    game.status()
}

#[test]
fn rollout_uct_never_loses_to_the_perfect_player() {
    let mut draws = 0;
    for seed in 0..100 {
        let mut mcts = MctsBot::uct(2_000, seed).unwrap();
        let mut perfect = MinimaxBot::new(Some(1000 + seed));
        let (status, mcts_side) = if seed % 2 == 0 {
            (
                play(TicTacToe::default(), &mut mcts, &mut perfect),
                Player::First,
            )
        } else {
            (
                play(TicTacToe::default(), &mut perfect, &mut mcts),
                Player::Second,
            )
        };
        assert_ne!(
            status,
            Status::Won(mcts_side.other()),
            "mcts lost game {seed}"
        );
        draws += usize::from(status == Status::Draw);
    }
    assert_eq!(draws, 100, "nobody beats the perfect player");
}

#[test]
fn minimax_reproduces_the_known_tictactoe_facts() {
    let mut solver = Minimax::new();
    let empty = TicTacToe::default();
    assert_eq!(known("perfect_play_result"), "draw");
    assert_eq!(solver.value(&empty).unwrap(), 0.0);
    let reachable: usize = known("reachable_positions_incl_empty").parse().unwrap();
    assert_eq!(solver.solved(), reachable);
    // Every first move draws; a corner answered by an edge loses for O.
    assert_eq!(
        solver.best_actions(&empty).unwrap(),
        (0..9).collect::<Vec<_>>()
    );
    let corner_edge = TicTacToe::from_moves("a1 b1").unwrap();
    assert_eq!(solver.value(&corner_edge).unwrap(), 1.0);
    let mut bot = MinimaxBot::new(None);
    let d = bot.choose(&empty).unwrap();
    assert_eq!((d.action, d.value), (0, Some(0.0)));
    assert_eq!(d.pv.len(), 9, "perfect play fills the board");
}

#[test]
fn the_perfect_player_beats_random_play() {
    let mut results = [0; 3];
    for seed in 0..100 {
        let mut perfect = MinimaxBot::new(Some(seed));
        let mut random = RandomBot::new(seed);
        let status = if seed % 2 == 0 {
            play(TicTacToe::default(), &mut perfect, &mut random)
        } else {
            play(TicTacToe::default(), &mut random, &mut perfect)
        };
        let perfect_side = if seed % 2 == 0 {
            Player::First
        } else {
            Player::Second
        };
        results[match status {
            Status::Won(p) if p == perfect_side => 0,
            Status::Draw => 1,
            _ => 2,
        }] += 1;
    }
    assert_eq!(results[2], 0, "the perfect player never loses: {results:?}");
    assert!(results[0] > 80, "and mostly wins: {results:?}");
}

#[test]
fn the_mcts_bot_keeps_its_tree_between_moves() {
    let mut bot = MctsBot::uct(1_000, 3).unwrap();
    let mut game = Connect4::default();
    let d = bot.choose(&game).unwrap();
    assert_eq!(d.pv[0], d.action);
    assert!(
        d.top.windows(2).all(|w| w[0].1 >= w[1].1),
        "top is best first"
    );
    bot.observe(&game, d.action);
    game.play(d.action);
    let reply = 3;
    bot.observe(&game, reply);
    game.play(reply);
    bot.choose(&game).unwrap();
    let r = bot.last_result().unwrap();
    assert_eq!(r.simulations, 1_000);
    assert!(
        r.visits.iter().sum::<u32>() > 1_000,
        "the reused subtree's visits count too"
    );
    // Without being told the moves, it searches the new position from scratch.
    let other = Connect4::from_moves("1122").unwrap();
    bot.choose(&other).unwrap();
    assert_eq!(bot.last_result().unwrap().visits.iter().sum::<u32>(), 1_000);
}

#[test]
fn mcts_beats_random_play_at_connect_four_and_go() {
    for seed in 0..6 {
        let mut mcts = MctsBot::uct(1_000, seed).unwrap();
        let mut random = RandomBot::new(seed);
        let (status, side) = if seed % 2 == 0 {
            (
                play(Connect4::default(), &mut mcts, &mut random),
                Player::First,
            )
        } else {
            (
                play(Connect4::default(), &mut random, &mut mcts),
                Player::Second,
            )
        };
        assert_eq!(status, Status::Won(side), "connect-four game {seed}");
    }
    let go = Go::new(GoConfig::with_size(5));
    for seed in 0..2 {
        let mut mcts = MctsBot::uct(500, seed).unwrap();
        let mut random = RandomBot::new(seed);
        let status = play(go.clone(), &mut mcts, &mut random);
        assert_eq!(status, Status::Won(Player::First), "Go 5x5 game {seed}");
    }
}

#[test]
fn bots_refuse_finished_games() {
    let over = TicTacToe::from_moves("a1 a2 b1 b2 c1").unwrap();
    let mut bots: Vec<Box<dyn Bot<TicTacToe>>> = vec![
        Box::new(RandomBot::new(0)),
        Box::new(MinimaxBot::new(None)),
        Box::new(MctsBot::uct(100, 0).unwrap()),
    ];
    for bot in &mut bots {
        assert_eq!(bot.choose(&over), Err(BotError::GameOver), "{}", bot.name());
    }
    assert_eq!(bots[2].name(), "mcts");
}
