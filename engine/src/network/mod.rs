//! The neural network: a two-headed residual policy/value net on Burn (AlphaGo Zero layout).
//!
//! - [`config`]: the architecture ([`NetSize`] chosen by the user, [`NetConfig`] with the game's
//!   shapes) and its FLOP count;
//! - [`model`]: the trainable [`Net`];
//! - [`layers`]: convolutions as matrix products on channels-last rows;
//! - [`fused`]: [`InferenceNet`], the eval-mode net with batch norm folded into the convolutions;
//! - [`evaluator`]: [`NetEvaluator`], the batched, masked, cached [`crate::Evaluator`];
//! - [`train`]: the loss, optimizers and the [`Trainer`];
//! - [`checkpoint`]: atomic checkpoint directories with checked metadata;
//! - [`allocator`]: [`tune_allocator`], which keeps the allocator from page-faulting every pass.
//!
//! Models carry no backend type: the device is picked at run time (`Device::flex()` on the CPU by
//! default), so a GPU build only changes the device passed in.

/// Burn, re-exported so dependents use the same version and features (for `Device`, tensors).
pub use burn;

pub mod allocator;
pub mod cache;
pub mod checkpoint;
pub mod config;
pub mod evaluator;
pub mod fused;
pub mod layers;
pub mod model;
pub mod train;

pub use allocator::tune_allocator;
pub use cache::EvalCache;
pub use checkpoint::{CheckpointMeta, config_hash};
pub use config::{NetConfig, NetSize};
pub use evaluator::{EvalOptions, NetEvaluator, SymmetryUse, masked_softmax};
pub use fused::InferenceNet;
pub use model::Net;
pub use train::{Batch, Losses, OptimizerKind, TrainConfig, Trainer, value_target};

/// A network error with a one-line message fit for a person: a mismatched or corrupt checkpoint,
/// a malformed batch, a bad configuration.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct NetError(pub String);
