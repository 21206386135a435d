//! The run store on each kind of store, against real servers started on the loopback interface
//! ([`servers`]): Azure Blob Storage (Azurite), Google Cloud Storage (fake-gcs-server), S3
//! (`s3s-fs`) and a folder; which conditional puts each honours, and that a race for a
//! conditional create, and for the learner's lease, has exactly one winner where they are.

use std::sync::{Arc, Barrier, Mutex};
use std::time::Duration;

use crate::servers::Server;
use rzero_selfplay::scaleout::Lease;
use rzero_selfplay::store::{Condition, Conditions, Put, Store};

/// One test at a time: each starts a server, and the machine has two cores.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

/// Puts, gets, lists, deletes and conditional puts on `store`, empty under its prefix.
fn assert_round_trips(store: &Store) {
    assert_eq!(store.get("a/x.bin").unwrap(), None);
    store.put("a/x.bin", b"one".to_vec()).unwrap();
    store.put("a/y.bin", b"two".to_vec()).unwrap();
    store.put("a/b/z.bin", b"three".to_vec()).unwrap();
    assert_eq!(store.get("a/x.bin").unwrap().as_deref(), Some(&b"one"[..]));
    assert_eq!(
        store.list("a").unwrap(),
        ["x.bin", "y.bin"],
        "only a/'s own"
    );
    store.delete("a/x.bin").unwrap();
    store.delete("a/x.bin").unwrap();
    assert_eq!(store.list("a").unwrap(), ["y.bin"]);

    let Put::Done(first) = store.put_if("c", b"1".to_vec(), Condition::Absent).unwrap() else {
        panic!("a create on {store:?}");
    };
    assert_eq!(
        store.put_if("c", b"2".to_vec(), Condition::Absent).unwrap(),
        Put::Lost
    );
    let (bytes, read) = store.get_versioned("c").unwrap().unwrap();
    assert_eq!((bytes.as_slice(), &read), (&b"1"[..], &first));
    let unchanged = Condition::Unchanged(read);
    let Put::Done(second) = store.put_if("c", b"3".to_vec(), unchanged.clone()).unwrap() else {
        panic!("an update on {store:?}");
    };
    assert_ne!(second, first);
    assert_eq!(
        store.put_if("c", b"4".to_vec(), unchanged).unwrap(),
        Put::Lost
    );
    assert_eq!(store.get("c").unwrap().as_deref(), Some(&b"3"[..]));
}

#[test]
fn an_azure_container_stores_objects_and_puts_conditionally() {
    let _one = one_at_a_time();
    let server = Server::azure();
    let store = Store::open_with(&server.url("run"), server.env_in_process()).unwrap();
    assert_round_trips(&store);
    let all = Conditions {
        create: true,
        update: true,
    };
    assert_eq!(store.conditions().unwrap(), all);
    assert_eq!(store.list("").unwrap(), ["c"], "the probe leaves nothing");
    // The objects are under the prefix, in the container.
    let whole = Store::open_with(&server.url(""), server.env_in_process()).unwrap();
    assert_eq!(whole.list("run/a").unwrap(), ["y.bin"]);
}

#[test]
fn an_s3_bucket_puts_conditionally() {
    let _one = one_at_a_time();
    let server = Server::s3();
    let store = Store::open_with(&server.url("run"), server.env()).unwrap();
    assert_round_trips(&store);
    let conditions = store.conditions().unwrap();
    assert!(conditions.create && conditions.update, "{conditions:?}");
}

#[test]
fn a_folder_creates_conditionally_but_cannot_replace_so() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path().to_str().unwrap()).unwrap();
    let created = store.put_if("c", b"1".to_vec(), Condition::Absent).unwrap();
    assert!(matches!(created, Put::Done(_)), "{created:?}");
    assert_eq!(
        store.put_if("c", b"2".to_vec(), Condition::Absent).unwrap(),
        Put::Lost
    );
    let conditions = store.conditions().unwrap();
    let create_only = Conditions {
        create: true,
        update: false,
    };
    assert_eq!(conditions, create_only);
    let (_, version) = store.get_versioned("c").unwrap().unwrap();
    assert_eq!(
        store
            .put_if("c", b"2".to_vec(), Condition::Unchanged(version))
            .unwrap(),
        Put::Unsupported
    );
    assert_eq!(store.list("").unwrap(), ["c"], "the probe leaves nothing");
}

#[test]
fn a_gcs_bucket_lists_and_gets_its_objects() {
    let _one = one_at_a_time();
    let seed: [(&str, &[u8]); 3] = [
        ("run/config.toml", b"[game]\nname = \"tictactoe\"\n"),
        ("run/replay/actors/a.0000000000001.000000.bin", b"RZREPLAY"),
        ("other/x", b"x"),
    ];
    let server = Server::gcs(&seed);
    let store = Store::open_with(&server.url("run"), server.env()).unwrap();
    assert_eq!(store.list("").unwrap(), ["config.toml"]);
    assert_eq!(
        store.list("replay/actors").unwrap(),
        ["a.0000000000001.000000.bin"]
    );
    assert_eq!(
        store.get("config.toml").unwrap().as_deref(),
        Some(seed[0].1)
    );
    assert_eq!(store.get("state.json").unwrap(), None);
    // The emulator's XML API takes no uploads: a put fails, in one line naming the object.
    let e = store
        .put("state.json", b"{}".to_vec())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("{}/state.json: ", server.url("run"))) && !e.contains('\n'),
        "{e}"
    );
}

/// `threads` stores on `url` racing to create each of `rounds` objects at the same moment:
/// how many won each.
fn create_race(url: &str, vars: &[(String, String)], threads: usize, rounds: usize) -> Vec<usize> {
    let barrier = Arc::new(Barrier::new(threads));
    let racers: Vec<_> = (0..threads)
        .map(|t| {
            let (url, vars, barrier) = (url.to_owned(), vars.to_vec(), barrier.clone());
            std::thread::spawn(move || {
                let store = Store::open_with(&url, vars).unwrap();
                (0..rounds)
                    .map(|round| {
                        barrier.wait();
                        let key = format!("race/{round}");
                        let put = store.put_if(&key, vec![t as u8], Condition::Absent);
                        matches!(put.unwrap(), Put::Done(_))
                    })
                    .collect::<Vec<bool>>()
            })
        })
        .collect();
    let won: Vec<Vec<bool>> = racers.into_iter().map(|r| r.join().unwrap()).collect();
    (0..rounds)
        .map(|round| won.iter().filter(|w| w[round]).count())
        .collect()
}

/// `threads` learners taking the lease of the run at `url` at the same moment: how many did,
/// and the refusals.
fn lease_race(url: &str, vars: &[(String, String)], threads: usize) -> (usize, Vec<String>) {
    let barrier = Arc::new(Barrier::new(threads));
    let racers: Vec<_> = (0..threads)
        .map(|_| {
            let (url, vars, barrier) = (url.to_owned(), vars.to_vec(), barrier.clone());
            std::thread::spawn(move || {
                let store = Arc::new(Store::open_with(&url, vars.clone()).unwrap());
                let renewals = Store::open_with(&url, vars).unwrap();
                store.conditions().unwrap();
                barrier.wait();
                let lease = Lease::acquire(store, renewals, Duration::from_secs(30));
                // Hold it until every racer has tried.
                barrier.wait();
                lease.map_err(|e| e.to_string())
            })
        })
        .collect();
    let results: Vec<_> = racers.into_iter().map(|r| r.join().unwrap()).collect();
    let won = results.iter().filter(|r| r.is_ok()).count();
    let refused = results.into_iter().filter_map(Result::err).collect();
    (won, refused)
}

fn assert_one_winner(won: &[usize], lease: (usize, Vec<String>)) {
    assert!(won.iter().all(|&n| n == 1), "winners per round: {won:?}");
    let (held, refused) = lease;
    assert_eq!(held, 1, "{refused:?}");
    assert!(
        refused.iter().all(|e| e.contains("already has a learner")),
        "{refused:?}"
    );
}

#[test]
fn racing_creates_and_leases_on_a_folder_have_one_winner() {
    let _one = one_at_a_time();
    let dir = tempfile::tempdir().unwrap();
    let url = dir.path().to_str().unwrap();
    assert_one_winner(&create_race(url, &[], 8, 20), lease_race(url, &[], 8));
}

#[test]
fn racing_creates_and_leases_on_azure_have_one_winner() {
    let _one = one_at_a_time();
    let server = Server::azure();
    let (url, vars) = (server.url("run"), server.env_in_process());
    assert_one_winner(&create_race(&url, &vars, 8, 20), lease_race(&url, &vars, 8));
}
