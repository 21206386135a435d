//! The learner's lease: one object naming the learner that holds the run and when it last
//! renewed. A second learner is refused while the lease is live; a killed learner's lease
//! expires after its time to live, so a restarted one can take the run over.
//!
//! Where the store honours conditional puts ([`Store::conditions`]) taking the lease is atomic:
//! a new lease is created only if there is none, an expired one (and each renewal) replaces
//! only the version read, so of two learners racing exactly one wins. Where it does not, the
//! lease is written, then read back after [`SETTLE`]: two learners starting within that time
//! of each other could still both pass.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::{LEASE, now_ms};
use crate::error::Error;
use crate::store::{Condition, Conditions, Put, Store, Version};

/// The lease object.
#[derive(Clone, PartialEq, Eq, Debug, Serialize, Deserialize)]
pub struct LeaseRecord {
    /// Who holds it: host, process, start time and a count of the process's leases.
    pub holder: String,
    /// When it was last renewed (ms since the Unix epoch).
    pub renewed_ms: u64,
    /// How long it stays live without renewal (ms).
    pub ttl_ms: u64,
}

impl LeaseRecord {
    fn is_live(&self, now: u64) -> bool {
        now < self.renewed_ms.saturating_add(self.ttl_ms)
    }

    /// `holder`'s lease, renewed now.
    fn now(holder: &str, ttl_ms: u64) -> Vec<u8> {
        let record = LeaseRecord {
            holder: holder.to_owned(),
            renewed_ms: now_ms(),
            ttl_ms,
        };
        serde_json::to_vec(&record).expect("a lease serializes")
    }
}

/// A held lease, renewed by a thread of its own until dropped (or lost to another learner).
pub struct Lease {
    holder: String,
    store: Arc<Store>,
    stop: Arc<AtomicBool>,
    lost: Arc<AtomicBool>,
    renewer: Option<JoinHandle<()>>,
}

/// Where conditional puts are not honoured: how long a new lease waits before checking that
/// it was not taken at the same moment.
const SETTLE: Duration = Duration::from_millis(300);

impl Lease {
    /// Takes the lease of the run in `store`, which `renewals` (a second handle on the same
    /// store) keeps renewing; refuses while another learner's lease is live.
    pub fn acquire(store: Arc<Store>, renewals: Store, ttl: Duration) -> Result<Lease, Error> {
        // Unique to this learner, also among learners of one process (as in the tests).
        static TAKEN: AtomicU64 = AtomicU64::new(0);
        let n = TAKEN.fetch_add(1, Ordering::Relaxed);
        let holder = format!("{}-{}-{}-{n}", hostname(), std::process::id(), now_ms());
        let ttl_ms = ttl.as_millis() as u64;
        let conditions = store.conditions()?;
        let version = take(&store, &holder, ttl_ms, conditions)?;
        // Renewals replace the version held only where the store can.
        let version = version.filter(|_| conditions.update);
        let (stop, lost) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        let renewer = {
            let (holder, stop, lost) = (holder.clone(), stop.clone(), lost.clone());
            std::thread::spawn(move || renew(&renewals, &holder, ttl_ms, version, &stop, &lost))
        };
        Ok(Lease {
            holder,
            store,
            stop,
            lost,
            renewer: Some(renewer),
        })
    }

    /// Fails once another learner has taken the lease over (this one stalled past its time to
    /// live): it must not publish any more.
    pub fn check(&self) -> Result<(), Error> {
        if self.lost.load(Ordering::Relaxed) {
            return Err(Error::Role(format!(
                "{}: another learner took the lease over; stopping",
                self.store.url()
            )));
        }
        Ok(())
    }

    /// Stops renewing and gives the lease up, so another learner can start at once.
    pub fn release(mut self) -> Result<(), Error> {
        self.stop_renewing();
        if read(&self.store)?.is_some_and(|(l, _)| l.holder == self.holder) {
            self.store.delete(LEASE)?;
        }
        Ok(())
    }

    fn stop_renewing(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(renewer) = self.renewer.take() {
            let _ = renewer.join();
        }
    }
}

impl Drop for Lease {
    fn drop(&mut self) {
        self.stop_renewing();
    }
}

/// Takes the lease for `holder`: creates it where there is none, replaces it where it expired
/// (or is damaged); the version written, where the store gives one.
fn take(
    store: &Store,
    holder: &str,
    ttl_ms: u64,
    conditions: Conditions,
) -> Result<Option<Version>, Error> {
    let current = store.get_versioned(LEASE)?;
    let record = current
        .as_ref()
        .and_then(|(bytes, _)| serde_json::from_slice::<LeaseRecord>(bytes).ok());
    if let Some(other) = record.filter(|l| l.is_live(now_ms())) {
        return Err(held(store, &other));
    }
    let condition = match current {
        None if conditions.create => Condition::Absent,
        Some((_, version)) if conditions.update => Condition::Unchanged(version),
        _ => return settle(store, holder, ttl_ms),
    };
    match store.put_if(LEASE, LeaseRecord::now(holder, ttl_ms), condition)? {
        Put::Done(version) => Ok(Some(version)),
        // Another learner got there first, unless a retried put found its own write.
        Put::Lost => match read(store)? {
            Some((mine, version)) if mine.holder == holder => Ok(Some(version)),
            Some((other, _)) => Err(held(store, &other)),
            None => Err(vanished(store)),
        },
        Put::Unsupported => settle(store, holder, ttl_ms),
    }
}

/// Takes the lease without a conditional put: writes it, waits, and reads it back.
fn settle(store: &Store, holder: &str, ttl_ms: u64) -> Result<Option<Version>, Error> {
    store.put(LEASE, LeaseRecord::now(holder, ttl_ms))?;
    std::thread::sleep(SETTLE);
    match read(store)? {
        Some((record, _)) if record.holder == holder => Ok(None),
        Some((other, _)) => Err(held(store, &other)),
        None => Err(vanished(store)),
    }
}

/// The lease in `store` and its version, if any; a damaged one counts as none.
fn read(store: &Store) -> Result<Option<(LeaseRecord, Version)>, Error> {
    Ok(store.get_versioned(LEASE)?.and_then(|(bytes, version)| {
        let record = serde_json::from_slice(&bytes).ok()?;
        Some((record, version))
    }))
}

fn held(store: &Store, other: &LeaseRecord) -> Error {
    let age = now_ms().saturating_sub(other.renewed_ms) as f64 / 1000.0;
    let left = other.ttl_ms as f64 / 1000.0 - age;
    Error::Role(format!(
        "{} already has a learner ({}, renewed {age:.1}s ago); stop it, or if it died, start \
         again in {:.0}s when its lease expires",
        store.url(),
        other.holder,
        left.max(0.0)
    ))
}

fn vanished(store: &Store) -> Error {
    Error::Role(format!("{}: the lease vanished", store.url()))
}

/// Renews the lease every quarter of its time to live until `stop`, replacing `version` where
/// the store can (and checking the holder first where it cannot); sets `lost` and stops if
/// another holder appears.
fn renew(
    store: &Store,
    holder: &str,
    ttl_ms: u64,
    mut version: Option<Version>,
    stop: &AtomicBool,
    lost: &AtomicBool,
) {
    let tick = Duration::from_millis(50);
    let every = Duration::from_millis(ttl_ms / 4).max(tick);
    let mut waited = Duration::ZERO;
    while !stop.load(Ordering::Relaxed) {
        std::thread::sleep(tick);
        waited += tick;
        if waited < every {
            continue;
        }
        waited = Duration::ZERO;
        let renewed = match &version {
            Some(v) => renew_unchanged(store, holder, ttl_ms, v),
            None => renew_checked(store, holder, ttl_ms),
        };
        match renewed {
            Ok(Renewal::Held(next)) => {
                version = next;
                super::heartbeat();
            }
            Ok(Renewal::Lost) => {
                lost.store(true, Ordering::Relaxed);
                return;
            }
            Err(e) => eprintln!("selfplay: warning: cannot renew the lease: {e}"),
        }
    }
}

/// What a renewal found.
enum Renewal {
    /// The lease is still ours, now at this version (where the store gives one).
    Held(Option<Version>),
    /// Another learner holds it.
    Lost,
}

/// Replaces the lease if it is still at `version`.
fn renew_unchanged(
    store: &Store,
    holder: &str,
    ttl_ms: u64,
    version: &Version,
) -> Result<Renewal, Error> {
    let unchanged = Condition::Unchanged(version.clone());
    Ok(
        match store.put_if(LEASE, LeaseRecord::now(holder, ttl_ms), unchanged)? {
            Put::Done(next) => Renewal::Held(Some(next)),
            Put::Unsupported => return renew_checked(store, holder, ttl_ms),
            // Changed: by another learner, unless a retried put found its own write.
            Put::Lost => match read(store)? {
                Some((record, next)) if record.holder == holder => Renewal::Held(Some(next)),
                _ => Renewal::Lost,
            },
        },
    )
}

/// Rewrites the lease unless another learner holds it.
fn renew_checked(store: &Store, holder: &str, ttl_ms: u64) -> Result<Renewal, Error> {
    if read(store)?.is_some_and(|(record, _)| record.holder != holder) {
        return Ok(Renewal::Lost);
    }
    store.put(LEASE, LeaseRecord::now(holder, ttl_ms))?;
    Ok(Renewal::Held(None))
}

/// This machine's name (a pod's name on Kubernetes), or `host`.
pub(crate) fn hostname() -> String {
    let name = std::env::var("HOSTNAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .unwrap_or_default();
    let clean: String = name
        .trim()
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
        .take(48)
        .collect();
    if clean.is_empty() {
        "host".into()
    } else {
        clean
    }
}
