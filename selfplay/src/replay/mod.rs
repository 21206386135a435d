//! Training samples from self-play: compact storage, per-iteration chunk files and the replay
//! window that training batches are drawn from.
//!
//! The module knows no game: a [`ChunkSpec`] names the game and its encoding, and symmetries for
//! augmentation are passed in.

mod chunk;
mod sample;
mod window;

pub use chunk::{
    CHUNK_FORMAT, Chunk, ChunkHeader, ChunkSpec, Corruption, ReplayError, decode_chunk,
    encode_chunk, read_chunk, read_header, write_chunk,
};
pub use sample::Sample;
pub use window::{ReplayWindow, list_chunks};
