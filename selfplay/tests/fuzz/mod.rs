//! What the property tests of damaged files share: damage, and a snapshot of a directory to
//! show that nothing was written.

use std::collections::BTreeMap;
use std::path::Path;

use proptest::prelude::*;

/// Every file and folder below `dir`, with the files' contents.
pub fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut files = BTreeMap::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.insert(format!("{}/", path.display()), Vec::new());
            files.extend(snapshot(&path));
        } else {
            files.insert(path.display().to_string(), std::fs::read(&path).unwrap());
        }
    }
    files
}

/// `bytes` with a few bytes replaced or inserted, then perhaps cut short.
pub fn damaged(bytes: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    let edits = prop::collection::vec(
        (any::<prop::sample::Index>(), any::<u8>(), any::<bool>()),
        0..4,
    );
    (edits, any::<prop::sample::Index>(), any::<bool>()).prop_map(move |(edits, cut, short)| {
        let mut out = bytes.clone();
        for (at, byte, insert) in edits {
            let at = at.index(out.len() + 1);
            if insert || at == out.len() {
                out.insert(at, byte);
            } else {
                out[at] = byte;
            }
        }
        if short {
            out.truncate(cut.index(out.len() + 1));
        }
        out
    })
}

/// Arbitrary bytes, up to `max`.
pub fn noise(max: usize) -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(any::<u8>(), 0..max)
}
