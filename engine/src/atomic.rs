//! Crash-safe file writing: write a temporary file beside the target, sync it, rename it over.
//!
//! A reader (or a run resumed after `kill -9`) sees either the old file or the new one, never a
//! torn write. Line logs ([`append_line`]) repair an append that was cut short instead.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Atomically replaces `path` with `bytes`.
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = temp_path(path);
    let result = (|| {
        let mut file = File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::rename(&tmp, path)?;
        sync_parent(path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A temporary name in the same directory (so the rename stays on one file system), unique to this
/// process and call, so concurrent writers (of one target too: the last rename wins) never
/// collide. Always `.NAME.PID.N.tmp`.
pub fn temp_path(path: &Path) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let n = CALLS.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

/// Syncs the directory holding `path`, so a completed rename survives a power cut.
pub fn sync_parent(path: &Path) -> io::Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => File::open(dir)?.sync_all(),
        _ => Ok(()),
    }
}

/// Appends `line` (a whole line, newline included) to the log at `path` (created if missing),
/// then flushes and syncs. An unterminated last line is an interrupted earlier append: it is cut
/// off first, unless `complete` accepts it (a line edited by hand), which is then terminated.
pub fn append_line(path: &Path, line: &[u8], complete: impl Fn(&[u8]) -> bool) -> io::Result<()> {
    let mut file = OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .open(path)?;
    repair_tail(&mut file, complete)?;
    file.write_all(line)?;
    file.flush()?;
    file.sync_all()
}

/// Makes a non-empty log end in a newline (see [`append_line`]).
fn repair_tail(file: &mut File, complete: impl Fn(&[u8]) -> bool) -> io::Result<()> {
    if file.seek(SeekFrom::End(0))? == 0 {
        return Ok(());
    }
    file.seek(SeekFrom::End(-1))?;
    let mut last = [0u8];
    file.read_exact(&mut last)?;
    if last[0] == b'\n' {
        return Ok(());
    }
    let mut bytes = Vec::new();
    file.seek(SeekFrom::Start(0))?;
    file.read_to_end(&mut bytes)?;
    let start = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
    if complete(&bytes[start..]) {
        file.write_all(b"\n")
    } else {
        file.set_len(start as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_contents_and_leaves_no_temp_file() {
        let dir = std::env::temp_dir().join(format!("rzero-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("data.bin");
        write(&target, b"first").unwrap();
        write(&target, b"second").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"second");
        let leftovers = fs::read_dir(&dir).unwrap().count();
        assert_eq!(leftovers, 1, "only the target remains");
        fs::remove_dir_all(&dir).unwrap();
    }
}
