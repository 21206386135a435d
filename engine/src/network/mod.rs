//! The neural network: a two-headed residual policy/value net on Burn (AlphaGo Zero layout).
//!
//! - [`config`]: the architecture ([`NetSize`] chosen by the user, [`NetConfig`] with the game's
//!   shapes) and its FLOP count;
//! - [`layers`]: convolutions as matrix products on channels-last rows, and the trainable
//!   convolution [`layers::ConvBn`];
//! - [`desc`]: the net's layers listed once ([`desc::Layers`]) and its folded, backend-neutral
//!   description ([`desc::HostNet`]);
//! - [`model`]: the trainable [`Net`] and the forward pass of the Burn tensor program;
//! - [`infer`]: [`InferenceNet`], the folded net on one of two peer backends: rzero's CPU
//!   kernels, or the Burn tensor program on any other device;
//! - [`evaluator`]: [`NetEvaluator`], the batched, masked, cached [`crate::Evaluator`];
//! - [`train`]: the loss, optimizers and the [`Trainer`];
//! - [`checkpoint`]: atomic checkpoint directories with checked metadata;
//! - [`allocator`]: [`tune_allocator`], which keeps the allocator from page-faulting every pass;
//! - [`device`]: [`DeviceChoice`], the device a person names (`cpu`, `wgpu`, `cuda:1`), and
//!   the Burn device it opens.
//!
//! Heads: the output heads (policy and value) are what the search reads; the auxiliary heads
//! (KataGo's ownership and score) are training targets that only analysis reads.
//!
//! Models carry no backend type: the device is picked at run time (the CPU by default, a GPU
//! backend where the binary was built with its feature), so a GPU build only changes the device
//! passed in.
//!
//! Modules depend downwards only: `config` and `device` at the bottom, then `error`, `layers`,
//! `desc`, `model`, `infer`, `train`, `checkpoint`, and `cache` and `evaluator` on top.

/// Burn, re-exported so dependents use the same version and features (for `Device`, tensors).
pub use burn;

pub mod allocator;
pub mod cache;
pub mod checkpoint;
pub mod config;
pub mod desc;
pub mod device;
mod error;
pub mod evaluator;
pub mod infer;
pub mod layers;
pub mod model;
pub mod train;

pub use allocator::tune_allocator;
pub use cache::EvalCache;
pub use checkpoint::{CheckpointMeta, config_hash};
pub use config::{NetConfig, NetSize};
pub use device::{DeviceChoice, DeviceError};
pub use error::NetError;
pub use evaluator::{EvalOptions, NetEvaluator, SymmetryUse, masked_softmax};
pub use infer::{InferenceNet, Isa};
pub use model::Net;
pub use train::{
    Batch, DEFAULT_OWNERSHIP_WEIGHT, DEFAULT_SCORE_WEIGHT, Losses, OptimizerKind, TrainConfig,
    Trainer, value_target,
};
