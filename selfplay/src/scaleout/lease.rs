//! The learner's lease: one object naming the learner that holds the run and when it last
//! renewed. A second learner is refused while the lease is live; a killed learner's lease
//! expires after its time to live, so a restarted one can take the run over.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::{LEASE, now_ms};
use crate::error::Error;
use crate::store::Store;

/// The lease object.
#[derive(Clone, PartialEq, Eq, Debug, Serialize, Deserialize)]
pub struct LeaseRecord {
    /// Who holds it: host, process and start time.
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
}

/// A held lease, renewed by a thread of its own until dropped (or lost to another learner).
pub struct Lease {
    holder: String,
    store: Arc<Store>,
    stop: Arc<AtomicBool>,
    lost: Arc<AtomicBool>,
    renewer: Option<JoinHandle<()>>,
}

/// How long a new lease waits before checking it was not taken at the same moment.
const SETTLE: Duration = Duration::from_millis(300);

impl Lease {
    /// Takes the lease of the run in `store`, which `renewals` (a second handle on the same
    /// store) keeps renewing; refuses while another learner's lease is live.
    pub fn acquire(store: Arc<Store>, renewals: Store, ttl: Duration) -> Result<Lease, Error> {
        let holder = format!("{}-{}-{}", hostname(), std::process::id(), now_ms());
        let ttl_ms = ttl.as_millis() as u64;
        if let Some(other) = read(&store)?.filter(|l| l.is_live(now_ms())) {
            return Err(held(&store, &other));
        }
        write(&store, &holder, ttl_ms)?;
        std::thread::sleep(SETTLE);
        match read(&store)? {
            Some(record) if record.holder == holder => {}
            Some(other) => return Err(held(&store, &other)),
            None => return Err(Error::Role(format!("{}: the lease vanished", store.url()))),
        }
        let (stop, lost) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        let renewer = {
            let (holder, stop, lost) = (holder.clone(), stop.clone(), lost.clone());
            std::thread::spawn(move || renew(&renewals, &holder, ttl_ms, &stop, &lost))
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
        if read(&self.store)?.is_some_and(|l| l.holder == self.holder) {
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

/// The lease in `store`, if any; a damaged one counts as none.
fn read(store: &Store) -> Result<Option<LeaseRecord>, Error> {
    Ok(store
        .get(LEASE)?
        .and_then(|bytes| serde_json::from_slice(&bytes).ok()))
}

fn write(store: &Store, holder: &str, ttl_ms: u64) -> Result<(), Error> {
    let record = LeaseRecord {
        holder: holder.to_owned(),
        renewed_ms: now_ms(),
        ttl_ms,
    };
    let json = serde_json::to_vec(&record).expect("a lease serializes");
    Ok(store.put(LEASE, json)?)
}

fn held(store: &Store, other: &LeaseRecord) -> Error {
    let age = now_ms().saturating_sub(other.renewed_ms) as f64 / 1000.0;
    let left = other.ttl_ms as f64 / 1000.0 - age;
    Error::Role(format!(
        "{} already has a learner ({}, renewed {age:.1}s ago); stop it, or if it died, start \
         again in {left:.0}s when its lease expires",
        store.url(),
        other.holder
    ))
}

/// Renews the lease every quarter of its time to live until `stop`; sets `lost` and stops if
/// another holder appears.
fn renew(store: &Store, holder: &str, ttl_ms: u64, stop: &AtomicBool, lost: &AtomicBool) {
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
        match read(store) {
            Ok(Some(record)) if record.holder != holder => {
                lost.store(true, Ordering::Relaxed);
                return;
            }
            Ok(_) => {
                if let Err(e) = write(store, holder, ttl_ms) {
                    eprintln!("selfplay: warning: cannot renew the lease: {e}");
                }
            }
            Err(e) => eprintln!("selfplay: warning: cannot read the lease: {e}"),
        }
    }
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
