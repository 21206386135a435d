//! A run shared by machines: one `selfplay learner` and any number of `selfplay actor`s over a
//! run in an object store ([`crate::store`]), the way Minigo's workers and KataGo's clients feed
//! one trainer.
//!
//! The store holds today's run layout ([`rzero_engine::run`]), which the learner mirrors from
//! a local working copy, plus what the roles exchange:
//!
//! ```text
//! replay/actors/ID.SESSION.SEQ.bin   a chunk of games from one actor (its header's iteration
//!                                    is the network version that played them)
//! replay/chunk-000012.sources        the actor chunks that iteration 12 took in
//! lease.json                         the learner's lease (one learner per run)
//! ```
//!
//! Actors fetch `latest` between chunks and play with it; the learner gathers new chunks into
//! each iteration ([`Ingest`]), trains, evaluates and publishes a checkpoint every iteration.

mod actor;
mod ingest;
mod learner;
mod lease;
mod mirror;

pub use actor::{ActorOptions, run_actor};
pub use ingest::Ingest;
pub use learner::{LearnerOptions, run_learner};
pub use lease::{Lease, LeaseRecord};

/// Where actors put their chunks.
pub const ACTOR_CHUNKS: &str = "replay/actors";

/// The learner's lease object.
pub const LEASE: &str = "lease.json";

/// The object name of an actor's chunk `seq` in its session `session` (a start time, so a
/// restarted actor never reuses a name).
pub fn chunk_name(actor: &str, session: u64, seq: u64) -> String {
    format!("{actor}.{session:013}.{seq:06}.bin")
}

/// The actor of a chunk's object name; `None` for names that are not actor chunks.
pub fn chunk_actor(name: &str) -> Option<&str> {
    let stem = name.strip_suffix(".bin")?;
    let mut parts = stem.rsplitn(3, '.');
    let (seq, session, actor) = (parts.next()?, parts.next()?, parts.next()?);
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (digits(seq) && digits(session) && is_actor_id(actor)).then_some(actor)
}

/// Whether `id` may name an actor: letters, digits, `-` and `_`.
pub fn is_actor_id(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= 64
        && id
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

/// The variable naming the file a role touches as a sign of life, for a liveness probe.
pub const HEARTBEAT: &str = "RZERO_HEARTBEAT";

/// Touches the file `$RZERO_HEARTBEAT` names (when set), at most once a second: the learner
/// on each renewal of its lease, an actor each time it has read the run's state (or looked
/// for a run not created yet).
pub(crate) fn heartbeat() {
    use std::sync::Mutex;
    use std::time::{Duration, Instant};
    static LAST: Mutex<Option<Instant>> = Mutex::new(None);
    let Some(path) = std::env::var_os(HEARTBEAT) else {
        return;
    };
    let mut last = LAST.lock().unwrap_or_else(|e| e.into_inner());
    if last.is_some_and(|t| t.elapsed() < Duration::from_secs(1)) {
        return;
    }
    let first = last.is_none();
    *last = Some(Instant::now());
    if let Err(e) = std::fs::write(&path, format!("{}\n", now_ms()))
        && first
    {
        eprintln!("selfplay: warning: cannot write {HEARTBEAT} {path:?}: {e}");
    }
}

/// Milliseconds since the Unix epoch.
pub(crate) fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}

/// The store key of a file of the run directory rooted at `root`.
pub(crate) fn key_of(root: &std::path::Path, path: &std::path::Path) -> String {
    let relative = path.strip_prefix(root).unwrap_or(path);
    let parts: Vec<String> = relative
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    parts.join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunk_names_give_back_their_actor() {
        let name = chunk_name("pod-7_a", 1_700_000_000_000, 12);
        assert_eq!(name, "pod-7_a.1700000000000.000012.bin");
        assert_eq!(chunk_actor(&name), Some("pod-7_a"));
        for foreign in [
            "chunk-000001.bin",
            "a.b.bin",
            "a.1.x.bin",
            "x.1.2.bin#3",
            "a b.1.2.bin",
        ] {
            assert_eq!(chunk_actor(foreign), None, "{foreign}");
        }
    }
}
