//! The statistics of results, needing no players: Elo by maximum likelihood and the SPRT.
//!
//! - [`elo`]: maximum-likelihood Elo ratings with confidence intervals and likelihood of
//!   superiority (Ordo-style), on [`mle`]'s Bradley-Terry fit, [`linalg`]'s small dense algebra
//!   and [`normal`]'s CDF;
//! - [`sprt`]: a sequential probability ratio test deciding whether a change gained Elo.

mod linalg;
mod mle;
mod normal;

pub mod elo;
pub mod sprt;
