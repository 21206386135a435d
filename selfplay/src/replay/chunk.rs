//! One iteration's samples as a compact binary file.
//!
//! Layout: the magic `RZREPLAY`, the header's length (u32, little-endian), the header, then the
//! payload (the samples). Header and payload are bincode 2 (standard config) via serde. The
//! header names the game, the input shape and the action count, so a chunk from another game
//! is refused, and it carries the payload's length and FNV-1a checksum, so a truncated or
//! damaged chunk is refused too.

use std::path::{Path, PathBuf};

use rzero_engine::{Game, Shape, atomic};
use serde::{Deserialize, Serialize};

use super::Sample;
use super::sample::SampleV1;
use rzero_engine::hash::fnv1a64;

/// Version of the chunk layout: 2 added each sample's ownership and score targets. Format 1
/// chunks still read, without them.
pub const CHUNK_FORMAT: u32 = 2;
const MAGIC: &[u8; 8] = b"RZREPLAY";
/// Headers are tiny; refuse to decode a length field that claims more.
const MAX_HEADER: usize = 1 << 16;
/// The most memory one chunk's samples may claim while decoding.
const MAX_PAYLOAD: usize = 1 << 34;

/// What a chunk's samples must look like: one game configuration's encoding.
#[derive(Clone, PartialEq, Eq, Debug, Serialize, Deserialize)]
pub struct ChunkSpec {
    /// `Game::NAME`.
    pub game: String,
    /// `Game::shape()`.
    pub shape: Shape,
    /// `Game::num_actions()`.
    pub num_actions: usize,
}

impl ChunkSpec {
    /// The spec of `game`'s configuration.
    pub fn of<G: Game>(game: &G) -> ChunkSpec {
        ChunkSpec {
            game: G::NAME.to_owned(),
            shape: game.shape(),
            num_actions: game.num_actions(),
        }
    }

    fn fits(&self, sample: &Sample) -> bool {
        let owners = sample.ownership.len();
        sample.planes_len() == self.shape.len()
            && sample.num_actions() == self.num_actions
            && (owners == 0 || owners == self.shape.cells())
    }
}

/// The header at the start of every chunk.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
pub struct ChunkHeader {
    /// [`CHUNK_FORMAT`] of the writer.
    pub format: u32,
    /// The game and encoding of the samples.
    pub spec: ChunkSpec,
    /// The iteration that generated the samples.
    pub iteration: u64,
    /// Number of samples.
    pub samples: u64,
    /// Bytes of payload after the header.
    pub payload_len: u64,
    /// FNV-1a of the payload.
    pub checksum: u64,
}

/// Why samples could not be written or read; always one line.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// An I/O error.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file is not a readable chunk (bad magic, truncated, damaged, newer format).
    #[error("{}: bad replay chunk: {reason}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: Corruption,
    },
    /// The chunk holds samples of another game or encoding.
    #[error("{}: replay chunk is for {found}, expected {expected}", path.display())]
    WrongGame {
        /// The file.
        path: PathBuf,
        /// The chunk's game and shape.
        found: String,
        /// The run's game and shape.
        expected: String,
    },
    /// A sample to write does not match the spec (a caller's bug).
    #[error("sample {index} has {planes} plane values and {actions} actions, expected {spec}")]
    BadSample {
        /// Index in the written slice.
        index: usize,
        /// Its plane values.
        planes: usize,
        /// Its action count.
        actions: usize,
        /// The spec, described.
        spec: String,
    },
}

/// What is wrong with a chunk that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum Corruption {
    /// The file does not start with the magic.
    #[error("not a replay chunk (no RZREPLAY magic)")]
    NoMagic,
    /// The header's length field claims more than there is (or than a header may hold).
    #[error("truncated header ({0} bytes announced)")]
    TruncatedHeader(usize),
    /// A format this build does not read.
    #[error("format {0} (this build reads 1 to {CHUNK_FORMAT})")]
    Format(u32),
    /// The payload's length is not the header's.
    #[error("truncated: {found} payload bytes, header says {announced}")]
    TruncatedPayload {
        /// Bytes after the header.
        found: usize,
        /// The header's `payload_len`.
        announced: u64,
    },
    /// The payload's checksum is not the header's.
    #[error("checksum mismatch (damaged file)")]
    Checksum,
    /// The payload holds another number of samples than the header says.
    #[error("{found} samples, header says {announced}")]
    SampleCount {
        /// Samples decoded.
        found: usize,
        /// The header's `samples`.
        announced: u64,
    },
    /// The header or payload is not bincode of the expected type.
    #[error("undecodable: {0}")]
    Undecodable(bincode::error::DecodeError),
    /// Bytes left over after the header or payload.
    #[error("{0} trailing bytes")]
    TrailingBytes(usize),
    /// A decoded sample does not fit the header's shape.
    #[error("sample {0} does not match the header's shape")]
    SampleShape(usize),
}

/// A chunk read back.
#[derive(Clone, PartialEq, Debug)]
pub struct Chunk {
    /// Its header.
    pub header: ChunkHeader,
    /// Its samples, in the order written.
    pub samples: Vec<Sample>,
}

/// Writes `samples` of `iteration` to `path` atomically; returns the bytes written.
pub fn write_chunk(
    path: &Path,
    spec: &ChunkSpec,
    iteration: u64,
    samples: &[Sample],
) -> Result<usize, ReplayError> {
    let bytes = encode_chunk(spec, iteration, samples)?;
    atomic::write(path, &bytes).map_err(|source| ReplayError::Io {
        path: path.to_owned(),
        source,
    })?;
    Ok(bytes.len())
}

/// The bytes of a chunk of `samples` of `iteration` (what [`write_chunk`] writes).
pub fn encode_chunk(
    spec: &ChunkSpec,
    iteration: u64,
    samples: &[Sample],
) -> Result<Vec<u8>, ReplayError> {
    if let Some((index, s)) = samples.iter().enumerate().find(|(_, s)| !spec.fits(s)) {
        return Err(ReplayError::BadSample {
            index,
            planes: s.planes_len(),
            actions: s.num_actions(),
            spec: describe(spec),
        });
    }
    let payload = encode(&samples);
    let header = encode(&ChunkHeader {
        format: CHUNK_FORMAT,
        spec: spec.clone(),
        iteration,
        samples: samples.len() as u64,
        payload_len: payload.len() as u64,
        checksum: fnv1a64(&payload),
    });
    let mut bytes = Vec::with_capacity(12 + header.len() + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&(header.len() as u32).to_le_bytes());
    bytes.extend_from_slice(&header);
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Reads a chunk and checks it against `spec`, its length and its checksum.
pub fn read_chunk(path: &Path, spec: &ChunkSpec) -> Result<Chunk, ReplayError> {
    let bytes = std::fs::read(path).map_err(|source| ReplayError::Io {
        path: path.to_owned(),
        source,
    })?;
    decode_chunk(&bytes, spec, path)
}

/// Decodes the bytes of a chunk and checks them against `spec`, their length and checksum;
/// errors name `path` (the file or object they came from).
pub fn decode_chunk(bytes: &[u8], spec: &ChunkSpec, path: &Path) -> Result<Chunk, ReplayError> {
    let corrupt = |reason: Corruption| ReplayError::Corrupt {
        path: path.to_owned(),
        reason,
    };
    let (header, payload) = split(bytes).map_err(corrupt)?;
    if header.spec != *spec {
        return Err(ReplayError::WrongGame {
            path: path.to_owned(),
            found: describe(&header.spec),
            expected: describe(spec),
        });
    }
    let samples = decode_payload(&header, payload).map_err(corrupt)?;
    if let Some(i) = samples
        .iter()
        .position(|s| !spec.fits(s) || !s.is_well_formed())
    {
        return Err(corrupt(Corruption::SampleShape(i)));
    }
    Ok(Chunk { header, samples })
}

/// Reads only the header (to list chunks cheaply).
pub fn read_header(path: &Path) -> Result<ChunkHeader, ReplayError> {
    let bytes = std::fs::read(path).map_err(|source| ReplayError::Io {
        path: path.to_owned(),
        source,
    })?;
    split(&bytes)
        .map(|(header, _)| header)
        .map_err(|reason| ReplayError::Corrupt {
            path: path.to_owned(),
            reason,
        })
}

/// Splits a chunk into its checked header and its payload.
fn split(bytes: &[u8]) -> Result<(ChunkHeader, &[u8]), Corruption> {
    if bytes.len() < 12 || &bytes[..8] != MAGIC {
        return Err(Corruption::NoMagic);
    }
    let header_len = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes")) as usize;
    let rest = &bytes[12..];
    if header_len > MAX_HEADER || header_len > rest.len() {
        return Err(Corruption::TruncatedHeader(header_len));
    }
    let header: ChunkHeader = decode::<_, MAX_HEADER>(&rest[..header_len])?;
    if !(1..=CHUNK_FORMAT).contains(&header.format) {
        return Err(Corruption::Format(header.format));
    }
    let payload = &rest[header_len..];
    if payload.len() as u64 != header.payload_len {
        return Err(Corruption::TruncatedPayload {
            found: payload.len(),
            announced: header.payload_len,
        });
    }
    Ok((header, payload))
}

fn decode_payload(header: &ChunkHeader, payload: &[u8]) -> Result<Vec<Sample>, Corruption> {
    if fnv1a64(payload) != header.checksum {
        return Err(Corruption::Checksum);
    }
    let samples: Vec<Sample> = if header.format == 1 {
        let old: Vec<SampleV1> = decode::<_, MAX_PAYLOAD>(payload)?;
        old.into_iter().map(Sample::from).collect()
    } else {
        decode::<_, MAX_PAYLOAD>(payload)?
    };
    if samples.len() as u64 != header.samples {
        return Err(Corruption::SampleCount {
            found: samples.len(),
            announced: header.samples,
        });
    }
    Ok(samples)
}

fn encode<T: Serialize>(value: &T) -> Vec<u8> {
    bincode::serde::encode_to_vec(value, bincode::config::standard())
        .expect("in-memory bincode encoding cannot fail")
}

/// Decodes a whole slice. The limit makes a damaged length field fail cleanly instead of asking
/// for a huge allocation.
fn decode<T: serde::de::DeserializeOwned, const LIMIT: usize>(
    bytes: &[u8],
) -> Result<T, Corruption> {
    let config = bincode::config::standard().with_limit::<LIMIT>();
    let (value, used) =
        bincode::serde::decode_from_slice(bytes, config).map_err(Corruption::Undecodable)?;
    if used != bytes.len() {
        return Err(Corruption::TrailingBytes(bytes.len() - used));
    }
    Ok(value)
}

fn describe(spec: &ChunkSpec) -> String {
    let s = spec.shape;
    format!(
        "{} ({}x{}x{} planes, {} actions)",
        spec.game, s.planes, s.height, s.width, spec.num_actions
    )
}
