//! The neural network: a two-headed residual policy/value net on Burn (AlphaGo Zero layout).
//!
//! - [`config`]: the architecture ([`NetSize`] chosen by the user, [`NetConfig`] with the game's
//!   shapes) and its FLOP count;
//! - [`model`]: the trainable [`Net`];
//! - [`layers`]: convolutions as matrix products on channels-last rows;
//! - [`fused`]: [`InferenceNet`], the eval-mode net with batch norm folded into the convolutions,
//!   run on the CPU by `cpu` (weights packed once, buffers reused) with the vector kernels of
//!   `kernels` and the Winograd 3x3 convolutions of `winograd`;
//! - [`evaluator`]: [`NetEvaluator`], the batched, masked, cached [`crate::Evaluator`];
//! - [`train`]: the loss, optimizers and the [`Trainer`];
//! - [`checkpoint`]: atomic checkpoint directories with checked metadata;
//! - [`allocator`]: [`tune_allocator`], which keeps the allocator from page-faulting every pass;
//! - [`device`]: [`DeviceChoice`], the device a person names (`cpu`, `wgpu`, `cuda:1`), and
//!   the Burn device it opens.
//!
//! Models carry no backend type: the device is picked at run time (the CPU by default, a GPU
//! backend where the binary was built with its feature), so a GPU build only changes the device
//! passed in.
//!
//! Modules depend downwards only: `error`, `config` and `device` at the bottom, then `kernels`,
//! `winograd`, `cpu`, `layers`, `model`, `fused`, `train`, `checkpoint`, and `cache` and
//! `evaluator` on top.

/// Burn, re-exported so dependents use the same version and features (for `Device`, tensors).
pub use burn;

pub mod allocator;
pub mod cache;
pub mod checkpoint;
pub mod config;
mod cpu;
pub mod device;
mod error;
pub mod evaluator;
pub mod fused;
mod kernels;
pub mod layers;
pub mod model;
pub mod train;
mod winograd;

pub use allocator::tune_allocator;
pub use cache::EvalCache;
pub use checkpoint::{CheckpointMeta, config_hash};
pub use config::{NetConfig, NetSize};
pub use device::{DeviceChoice, DeviceError};
pub use error::NetError;
pub use evaluator::{EvalOptions, NetEvaluator, SymmetryUse, masked_softmax};
pub use fused::InferenceNet;
pub use kernels::Isa;
pub use model::Net;
pub use train::{
    Batch, DEFAULT_OWNERSHIP_WEIGHT, DEFAULT_SCORE_WEIGHT, Losses, OptimizerKind, TrainConfig,
    Trainer, value_target,
};
