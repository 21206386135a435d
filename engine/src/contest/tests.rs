//! The runner and the pairs on one-pile Nim, where a pile that is a multiple of 4 is lost for
//! the side to move.

use rand::SeedableRng;
use rand::rngs::SmallRng;

use super::*;
use crate::bot::{Bot, MinimaxBot, RandomBot};
use crate::game::{Action, Game, Player, Status};
use crate::search::toy::{Nim, NimConfig};

fn nim(pile: u32) -> Nim {
    Nim::new(NimConfig { pile })
}

#[test]
fn perfect_players_split_pairs_and_the_first_mover_wins_a_won_pile() {
    let (mut a, mut b) = (MinimaxBot::new(Some(1)), MinimaxBot::new(Some(2)));
    let seats: [&mut dyn Contestant<Nim>; 2] = [&mut BotSeat(&mut a), &mut BotSeat(&mut b)];
    let games = play_pairs(&nim(10), seats, 6, 0, &mut SmallRng::seed_from_u64(3));
    assert_eq!(games.len(), 6);
    for (i, g) in games.iter().enumerate() {
        assert_eq!(g.played.ending, Ending::Rules(Status::Won(Player::First)));
        let a_side = [Player::First, Player::Second][i % 2];
        assert_eq!(g.a_side, a_side);
    }
    assert_eq!(mean_score(&games), 0.5);
}

#[test]
fn a_perfect_player_never_loses_a_pile_it_may_win() {
    // Pile 9 is won for the first mover: the perfect player wins every game it opens.
    let (mut perfect, mut random) = (MinimaxBot::new(Some(1)), RandomBot::new(2));
    let seats: [&mut dyn Contestant<Nim>; 2] =
        [&mut BotSeat(&mut perfect), &mut BotSeat(&mut random)];
    let games = play_pairs(&nim(9), seats, 40, 0, &mut SmallRng::seed_from_u64(4));
    for g in games.iter().filter(|g| g.a_side == Player::First) {
        assert_eq!(g.a_points(), 1.0, "{:?}", g.played.moves);
    }
    assert!(mean_score(&games) > 0.5);
}

/// Plays `action` whatever the position.
struct Stubborn(Action);

impl Bot<Nim> for Stubborn {
    fn name(&self) -> String {
        "stubborn".into()
    }
    fn choose(&mut self, _game: &Nim) -> Result<crate::bot::Decision, crate::bot::BotError> {
        Ok(crate::bot::Decision::just(self.0))
    }
}

#[test]
fn an_illegal_move_loses_and_forced_openings_are_played() {
    // Nim's actions are 0..3 (take 1..3); 7 is no move at all.
    let (mut bad, mut random) = (Stubborn(7), RandomBot::new(5));
    let never = std::sync::atomic::AtomicBool::new(false);
    let seats: [&mut dyn Contestant<Nim>; 2] = [&mut BotSeat(&mut random), &mut BotSeat(&mut bad)];
    // The forced first ply leaves the second seat to move.
    let played = play_game(&nim(10), &[0], seats, [0, 0], &never).unwrap();
    assert_eq!(played.moves.len(), 1, "{:?}", played.moves);
    assert_eq!(played.end.pile(), 9);
    let Ending::Lost { by, why } = &played.ending else {
        panic!("{:?}", played.ending)
    };
    assert_eq!(*by, Player::Second);
    assert!(matches!(why, Loss::Illegal(_)), "{why}");
    assert_eq!(played.ending.status(), Status::Won(Player::First));
}
