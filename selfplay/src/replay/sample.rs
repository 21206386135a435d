//! One training sample, stored compactly: binary planes and the legal mask are bit-packed.

use serde::{Deserialize, Serialize};

/// Encoded input planes: bit-packed where every value is 0 or 1 (all of rzero's planes but Go's
/// komi plane, which is constant and last), else raw. New variants go last: chunks written
/// before them still read.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
enum Planes {
    /// `len` values of 0.0/1.0, eight per byte, least significant bit first.
    Bits { len: u32, bits: Vec<u8> },
    /// Any other values.
    Floats(Vec<f32>),
    /// `len` bit-packed values as in `Bits`, then `tail` copies of `value`.
    BitsThenConstant {
        len: u32,
        bits: Vec<u8>,
        tail: u32,
        value: f32,
    },
}

impl Planes {
    /// The most compact exact form of `values`.
    fn compact(values: &[f32]) -> Planes {
        let binary = |v: &[f32]| v.iter().all(|&x| x == 0.0 || x == 1.0);
        let packed = |v: &[f32]| pack(v.iter().map(|&x| x == 1.0));
        if binary(values) {
            return Planes::Bits {
                len: values.len() as u32,
                bits: packed(values),
            };
        }
        let value = values[values.len() - 1];
        let tail = values.iter().rev().take_while(|&&x| x == value).count();
        let head = &values[..values.len() - tail];
        if binary(head) {
            return Planes::BitsThenConstant {
                len: head.len() as u32,
                bits: packed(head),
                tail: tail as u32,
                value,
            };
        }
        Planes::Floats(values.to_vec())
    }
}

/// A position from self-play with its training targets.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
pub struct Sample {
    planes: Planes,
    /// Legal-action mask, bit-packed over `policy.len()` actions.
    mask: Vec<u8>,
    /// Policy target over the whole action space (visit distribution of the search).
    pub policy: Vec<f32>,
    /// Game outcome for the side to move: +1 win, 0 draw, -1 loss.
    pub z: f32,
    /// Value of the search root for the side to move, in [-1, 1].
    pub root_value: f32,
    /// Which self-play game the position is from (unique within a run).
    pub game_id: u64,
    /// Plies played before the position.
    pub ply: u32,
    /// Each cell's final owner for the side to move (+1 its own, -1 the opponent's, 0
    /// neither's), set at the game's end; empty for games without territory.
    pub ownership: Vec<i8>,
    /// The final score margin for the side to move, set at the game's end; `None` for games
    /// not scored in points.
    pub score: Option<f32>,
}

/// A sample as chunk format 1 stored it, before the ownership and score targets.
#[derive(Deserialize)]
pub(super) struct SampleV1 {
    planes: Planes,
    mask: Vec<u8>,
    policy: Vec<f32>,
    z: f32,
    root_value: f32,
    game_id: u64,
    ply: u32,
}

impl From<SampleV1> for Sample {
    fn from(s: SampleV1) -> Sample {
        Sample {
            planes: s.planes,
            mask: s.mask,
            policy: s.policy,
            z: s.z,
            root_value: s.root_value,
            game_id: s.game_id,
            ply: s.ply,
            ownership: Vec::new(),
            score: None,
        }
    }
}

impl Sample {
    /// A sample of the position encoded as `planes`, with legal actions `mask` (one entry per
    /// action, as long as `policy`).
    pub fn new(
        planes: &[f32],
        mask: &[bool],
        policy: Vec<f32>,
        z: f32,
        root_value: f32,
        game_id: u64,
        ply: u32,
    ) -> Sample {
        debug_assert_eq!(mask.len(), policy.len());
        Sample {
            planes: Planes::compact(planes),
            mask: pack(mask.iter().copied()),
            policy,
            z,
            root_value,
            game_id,
            ply,
            ownership: Vec::new(),
            score: None,
        }
    }

    /// Number of floats in the encoded planes.
    pub fn planes_len(&self) -> usize {
        match &self.planes {
            Planes::Bits { len, .. } => *len as usize,
            Planes::Floats(values) => values.len(),
            Planes::BitsThenConstant { len, tail, .. } => (len + tail) as usize,
        }
    }

    /// Size of the action space.
    pub fn num_actions(&self) -> usize {
        self.policy.len()
    }

    /// Whether the planes are stored bit-packed (all of them, or all but a constant tail).
    pub fn is_packed(&self) -> bool {
        !matches!(self.planes, Planes::Floats(_))
    }

    /// Writes the planes into `out[..planes_len()]`.
    pub fn planes_into(&self, out: &mut [f32]) {
        match &self.planes {
            Planes::Bits { len, bits } => unpack(bits, &mut out[..*len as usize]),
            Planes::Floats(values) => out[..values.len()].copy_from_slice(values),
            Planes::BitsThenConstant {
                len,
                bits,
                tail,
                value,
            } => {
                let (head, rest) = out.split_at_mut(*len as usize);
                unpack(bits, head);
                rest[..*tail as usize].fill(*value);
            }
        }
    }

    /// The planes as floats.
    pub fn planes(&self) -> Vec<f32> {
        let mut out = vec![0.0; self.planes_len()];
        self.planes_into(&mut out);
        out
    }

    /// Writes the legal mask into `out[..num_actions()]`.
    pub fn mask_into(&self, out: &mut [bool]) {
        for (a, o) in out[..self.policy.len()].iter_mut().enumerate() {
            *o = bit(&self.mask, a);
        }
    }

    /// The legal mask.
    pub fn mask(&self) -> Vec<bool> {
        let mut out = vec![false; self.num_actions()];
        self.mask_into(&mut out);
        out
    }

    /// Whether the stored parts agree on their sizes (a decoded chunk is checked with this).
    pub(super) fn is_well_formed(&self) -> bool {
        let planes_ok = match &self.planes {
            Planes::Bits { len, bits } | Planes::BitsThenConstant { len, bits, .. } => {
                bits.len() == (*len as usize).div_ceil(8)
            }
            Planes::Floats(_) => true,
        };
        planes_ok && self.mask.len() == self.policy.len().div_ceil(8)
    }
}

fn pack(values: impl Iterator<Item = bool>) -> Vec<u8> {
    let mut bytes = Vec::new();
    for (i, v) in values.enumerate() {
        if i % 8 == 0 {
            bytes.push(0);
        }
        if v {
            *bytes.last_mut().expect("pushed above") |= 1 << (i % 8);
        }
    }
    bytes
}

/// Writes the first `out.len()` packed values as 0.0/1.0.
fn unpack(bits: &[u8], out: &mut [f32]) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = f32::from(u8::from(bit(bits, i)));
    }
}

fn bit(bytes: &[u8], i: usize) -> bool {
    (bytes[i / 8] >> (i % 8)) & 1 == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_planes_are_packed_and_restored() {
        let planes: Vec<f32> = (0..19).map(|i| f32::from(u8::from(i % 3 == 0))).collect();
        let mask = [true, false, true, true, false, false, false, true, true];
        let s = Sample::new(&planes, &mask, vec![0.1; 9], 1.0, 0.5, 3, 4);
        assert!(s.is_packed() && s.is_well_formed());
        assert_eq!(s.planes(), planes);
        assert_eq!(s.mask(), mask);
    }

    #[test]
    fn a_constant_last_plane_is_kept_beside_the_bits() {
        let mut planes: Vec<f32> = (0..20).map(|i| f32::from(u8::from(i % 3 == 0))).collect();
        planes.extend([-0.75; 9]);
        let s = Sample::new(&planes, &[true], vec![1.0], 0.0, 0.0, 0, 0);
        assert!(s.is_packed() && s.is_well_formed());
        assert_eq!(s.planes(), planes);
        assert_eq!(s.planes_len(), 29);
    }

    #[test]
    fn other_planes_are_kept_as_floats() {
        let planes = [0.0, 0.5, 1.0];
        let s = Sample::new(&planes, &[true], vec![1.0], 0.0, 0.0, 0, 0);
        assert!(!s.is_packed());
        assert_eq!(s.planes(), planes);
    }
}
