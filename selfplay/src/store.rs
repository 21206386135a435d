//! The object store a scaled-out run lives in, addressed by URL: a plain path or `file://` (the
//! local filesystem), `s3://bucket/prefix` (AWS S3, MinIO, any S3-compatible store),
//! `gs://bucket/prefix` (Google Cloud Storage) or `az://container/prefix` (Azure Blob Storage),
//! through the `object_store` crate; endpoints and credentials come from the variables that
//! crate's builders read (`AWS_*`, `GOOGLE_*`, `AZURE_*`).
//!
//! `object_store` is async; a [`Store`] owns a small runtime and offers blocking calls, so the
//! roles stay synchronous. Objects are put whole, so a reader never sees half of one. A call
//! that fails for a reason that may pass (the server stopped, the network down) is retried with
//! exponential backoff until [`Store::outage`] has passed, so a role outlives a store restart.
//! Conditional puts ([`Store::put_if`]) let one writer win a race; [`Store::conditions`] finds
//! out whether the store honours them.

use std::str::FromStr;
use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use object_store::path::Path as Key;
use object_store::{ObjectStore, ObjectStoreExt, PutMode, PutPayload, UpdateVersion};

/// The URL schemes this build reads.
pub const SCHEMES: &str = "a path, file://, s3://, gs://, az://";

/// Why the store could not be used; one line.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The URL names no store this build can open.
    #[error("{url}: {reason} (this build reads {SCHEMES})")]
    Url {
        /// The URL given.
        url: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A call failed for good, or kept failing for longer than the outage allowance.
    #[error("{url}/{key}: {message}")]
    Call {
        /// The store's URL.
        url: String,
        /// The object or prefix.
        key: String,
        /// The store's error.
        message: String,
    },
}

/// The version of an object as read or written: what [`Condition::Unchanged`] compares.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Version(UpdateVersion);

/// When a conditional put may write.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum Condition {
    /// Only if there is no such object.
    Absent,
    /// Only if the object is still at this version.
    Unchanged(Version),
}

/// What a conditional put did.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum Put {
    /// It wrote the object, now at this version.
    Done(Version),
    /// It did not: the condition failed (another writer got there first).
    Lost,
    /// The store cannot put under this condition.
    Unsupported,
}

/// Which conditional puts a store honours ([`Store::conditions`]).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct Conditions {
    /// [`Condition::Absent`]: create only if missing.
    pub create: bool,
    /// [`Condition::Unchanged`]: replace only an unchanged object.
    pub update: bool,
}

/// A run's store: objects under one prefix of one bucket or folder.
pub struct Store {
    url: String,
    inner: Arc<dyn ObjectStore>,
    prefix: Key,
    runtime: tokio::runtime::Runtime,
    conditions: OnceLock<Conditions>,
    /// How long a call keeps retrying an unreachable store before it gives up.
    pub outage: Duration,
}

impl std::fmt::Debug for Store {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Store({})", self.url)
    }
}

/// The longest pause between retries.
const MAX_BACKOFF: Duration = Duration::from_secs(5);

impl Store {
    /// Opens the store at `url`, configured from the process's environment; a plain path or
    /// `file://` folder is created if missing.
    pub fn open(url: &str) -> Result<Store, StoreError> {
        Store::open_with(url, std::env::vars())
    }

    /// Opens the store at `url` configured by `vars`: those of its scheme's prefix (`AWS_`,
    /// `GOOGLE_`, `AZURE_`) that `object_store` knows; others are ignored.
    pub fn open_with(
        url: &str,
        vars: impl IntoIterator<Item = (String, String)>,
    ) -> Result<Store, StoreError> {
        let bad = |reason: String| StoreError::Url {
            url: url.to_owned(),
            reason,
        };
        let (inner, prefix): (Arc<dyn ObjectStore>, Key) = match url.split_once("://") {
            None => (local(url).map_err(bad)?, Key::default()),
            Some(("file", path)) => (local(path).map_err(bad)?, Key::default()),
            Some((scheme @ ("s3" | "gs" | "az"), rest)) => {
                let (bucket, prefix) = rest.split_once('/').unwrap_or((rest, ""));
                if bucket.is_empty() {
                    return Err(bad("no bucket".into()));
                }
                let vars: Vec<(String, String)> = vars.into_iter().collect();
                let store = cloud(scheme, bucket, &vars).map_err(|e| bad(one_line(&e)))?;
                let prefix =
                    Key::parse(prefix.trim_end_matches('/')).map_err(|e| bad(one_line(&e)))?;
                (store, prefix)
            }
            Some((scheme, _)) => return Err(bad(format!("unknown scheme {scheme}://"))),
        };
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| bad(format!("cannot start the I/O runtime: {e}")))?;
        Ok(Store {
            url: url.trim_end_matches('/').to_owned(),
            inner,
            prefix,
            runtime,
            conditions: OnceLock::new(),
            outage: Duration::from_secs(15 * 60),
        })
    }

    /// The URL it was opened with.
    pub fn url(&self) -> &str {
        &self.url
    }

    /// Writes `bytes` as the whole object `key`, replacing any.
    pub fn put(&self, key: &str, bytes: Vec<u8>) -> Result<(), StoreError> {
        self.put_versioned(key, bytes).map(|_| ())
    }

    /// The object `key`, `None` when there is none.
    pub fn get(&self, key: &str) -> Result<Option<Vec<u8>>, StoreError> {
        Ok(self.get_versioned(key)?.map(|(bytes, _)| bytes))
    }

    /// The object `key` and its version, `None` when there is none.
    pub fn get_versioned(&self, key: &str) -> Result<Option<(Vec<u8>, Version)>, StoreError> {
        self.call(key, |store, path| async move {
            match store.get(&path).await {
                Ok(result) => {
                    let version = Version(UpdateVersion {
                        e_tag: result.meta.e_tag.clone(),
                        version: result.meta.version.clone(),
                    });
                    Ok(Some((result.bytes().await?.to_vec(), version)))
                }
                Err(object_store::Error::NotFound { .. }) => Ok(None),
                Err(e) => Err(e),
            }
        })
    }

    /// Writes `bytes` as the whole object `key` if `condition` holds, atomically where the
    /// store honours the condition ([`Store::conditions`]). A call retried after a lost reply
    /// may find its own write and answer [`Put::Lost`].
    pub fn put_if(
        &self,
        key: &str,
        bytes: Vec<u8>,
        condition: Condition,
    ) -> Result<Put, StoreError> {
        let payload = PutPayload::from(bytes);
        let mode = match condition {
            Condition::Absent => PutMode::Create,
            Condition::Unchanged(Version(version)) => PutMode::Update(version),
        };
        self.call(key, |store, path| {
            let (payload, mode) = (payload.clone(), mode.clone());
            async move {
                use object_store::Error as E;
                match store.put_opts(&path, payload, mode.into()).await {
                    Ok(result) => Ok(Put::Done(Version(result.into()))),
                    Err(E::AlreadyExists { .. } | E::Precondition { .. }) => Ok(Put::Lost),
                    Err(E::NotImplemented { .. } | E::NotSupported { .. }) => Ok(Put::Unsupported),
                    Err(e) => Err(e),
                }
            }
        })
    }

    /// Which conditional puts the store honours, found once by trying them on a scratch
    /// object: some stores refuse one (the local filesystem cannot replace conditionally), and
    /// some accept the condition but ignore it, which only a second try shows.
    pub fn conditions(&self) -> Result<Conditions, StoreError> {
        if let Some(found) = self.conditions.get() {
            return Ok(*found);
        }
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let key = format!("conditional-put-probe.{}.{nanos}", std::process::id());
        let create = matches!(
            self.put_if(&key, b"1".to_vec(), Condition::Absent)?,
            Put::Done(_)
        ) && self.put_if(&key, b"2".to_vec(), Condition::Absent)? == Put::Lost;
        let update = match self.put_versioned(&key, b"3".to_vec())? {
            Some(first) => {
                let unchanged = Condition::Unchanged(first);
                matches!(
                    self.put_if(&key, b"4".to_vec(), unchanged.clone())?,
                    Put::Done(_)
                ) && self.put_if(&key, b"5".to_vec(), unchanged)? == Put::Lost
            }
            None => false,
        };
        self.delete(&key)?;
        Ok(*self
            .conditions
            .get_or_init(|| Conditions { create, update }))
    }

    /// Writes `bytes` as `key`, replacing any; its version if the store gives one.
    fn put_versioned(&self, key: &str, bytes: Vec<u8>) -> Result<Option<Version>, StoreError> {
        let payload = PutPayload::from(bytes);
        self.call(key, |store, path| {
            let payload = payload.clone();
            async move {
                let result = store.put(&path, payload).await?;
                let known = result.e_tag.is_some() || result.version.is_some();
                Ok(known.then(|| Version(result.into())))
            }
        })
    }

    /// The names (without `dir/`) of the objects directly in `dir`, sorted.
    pub fn list(&self, dir: &str) -> Result<Vec<String>, StoreError> {
        let listed = self.call(dir, |store, path| async move {
            store.list_with_delimiter(Some(&path)).await
        })?;
        let mut names: Vec<String> = listed
            .objects
            .into_iter()
            .filter_map(|o| o.location.filename().map(str::to_owned))
            .collect();
        names.sort();
        Ok(names)
    }

    /// Removes the object `key` (nothing if there is none).
    pub fn delete(&self, key: &str) -> Result<(), StoreError> {
        self.call(key, |store, path| async move {
            match store.delete(&path).await {
                Err(object_store::Error::NotFound { .. }) => Ok(()),
                other => other,
            }
        })
    }

    /// Runs `op` on the object `key`, retrying errors that may pass with backoff.
    fn call<T, F, Fut>(&self, key: &str, op: F) -> Result<T, StoreError>
    where
        F: Fn(Arc<dyn ObjectStore>, Key) -> Fut,
        Fut: Future<Output = object_store::Result<T>>,
    {
        let path = self.key(key);
        let started = Instant::now();
        let mut pause = Duration::from_millis(100);
        let mut warned = false;
        loop {
            let result = self.runtime.block_on(op(self.inner.clone(), path.clone()));
            let e = match result {
                Ok(value) => {
                    if warned {
                        eprintln!("selfplay: {} is reachable again", self.url);
                    }
                    return Ok(value);
                }
                Err(e) => e,
            };
            if is_permanent(&e) || started.elapsed() + pause > self.outage {
                return Err(StoreError::Call {
                    url: self.url.clone(),
                    key: key.to_owned(),
                    message: one_line(&e),
                });
            }
            if !warned {
                eprintln!(
                    "selfplay: warning: {}/{key}: {}; retrying",
                    self.url,
                    one_line(&e)
                );
                warned = true;
            }
            std::thread::sleep(pause);
            pause = (pause * 2).min(MAX_BACKOFF);
        }
    }

    fn key(&self, key: &str) -> Key {
        let key = key.trim_matches('/');
        if self.prefix.as_ref().is_empty() {
            Key::from(key)
        } else {
            Key::from(format!("{}/{key}", self.prefix))
        }
    }
}

/// The bucket (S3, GCS) or container (Azure) `bucket`, configured by `vars`.
fn cloud(
    scheme: &str,
    bucket: &str,
    vars: &[(String, String)],
) -> object_store::Result<Arc<dyn ObjectStore>> {
    use object_store::{aws, azure, gcp};
    // Short of the outage allowance: a call that gives up here is retried by [`Store::call`].
    let retry = object_store::RetryConfig {
        max_retries: 3,
        retry_timeout: Duration::from_secs(10),
        ..Default::default()
    };
    let store: Arc<dyn ObjectStore> = match scheme {
        "s3" => Arc::new(
            settings(vars, "AWS_")
                .fold(aws::AmazonS3Builder::new(), |b, (k, v)| b.with_config(k, v))
                .with_bucket_name(bucket)
                .with_retry(retry)
                .build()?,
        ),
        "gs" => Arc::new(
            settings(vars, "GOOGLE_")
                .fold(gcp::GoogleCloudStorageBuilder::new(), |b, (k, v)| {
                    b.with_config(k, v)
                })
                .with_bucket_name(bucket)
                .with_retry(retry)
                .build()?,
        ),
        _ => Arc::new(
            settings(vars, "AZURE_")
                .fold(azure::MicrosoftAzureBuilder::new(), |b, (k, v)| {
                    b.with_config(k, v)
                })
                .with_container_name(bucket)
                .with_retry(retry)
                .build()?,
        ),
    };
    Ok(store)
}

/// The variables named `PREFIX...` that parse as a builder's keys (lowercased, as
/// `object_store`'s `from_env` reads them).
fn settings<'a, K: FromStr>(
    vars: &'a [(String, String)],
    prefix: &'a str,
) -> impl Iterator<Item = (K, &'a str)> + 'a {
    vars.iter().filter_map(move |(name, value)| {
        let key = name
            .starts_with(prefix)
            .then(|| name.to_ascii_lowercase())?;
        Some((key.parse().ok()?, value.as_str()))
    })
}

/// A local folder as a store (created if missing).
fn local(path: &str) -> Result<Arc<dyn ObjectStore>, String> {
    if path.is_empty() {
        return Err("empty path".into());
    }
    std::fs::create_dir_all(path).map_err(|e| format!("cannot create the folder: {e}"))?;
    let fs =
        object_store::local::LocalFileSystem::new_with_prefix(path).map_err(|e| one_line(&e))?;
    Ok(Arc::new(fs))
}

/// Errors retrying cannot fix: a bad request, credentials or permissions, a missing bucket
/// (a missing object is an answer, not an error), or any other 4xx or 501 (not implemented)
/// answer of the server's. What may pass: the server unreachable or answering another 5xx.
fn is_permanent(e: &object_store::Error) -> bool {
    use object_store::Error as E;
    matches!(
        e,
        E::InvalidPath { .. }
            | E::NotFound { .. }
            | E::NotSupported { .. }
            | E::NotImplemented { .. }
            | E::PermissionDenied { .. }
            | E::Unauthenticated { .. }
            | E::UnknownConfigurationKey { .. }
    ) || client_error(e)
}

/// Whether the server answered with a 4xx or 501 status: `object_store` gives such statuses
/// only in its message ("... status code: 400 Bad Request ..."), so an unreadable one counts as
/// not.
fn client_error(e: &object_store::Error) -> bool {
    let text = one_line(e);
    text.split("status code: ")
        .skip(1)
        .any(|rest| rest.starts_with('4') || rest.starts_with("501"))
}

/// `e` and its sources on one line.
fn one_line(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let part = s.to_string();
        if !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
        source = s.source();
    }
    text.replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_store_puts_gets_lists_and_deletes() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path().to_str().unwrap()).unwrap();
        assert_eq!(store.get("a/x.bin").unwrap(), None);
        store.put("a/x.bin", b"one".to_vec()).unwrap();
        store.put("a/y.bin", b"two".to_vec()).unwrap();
        assert_eq!(store.get("a/x.bin").unwrap().as_deref(), Some(&b"one"[..]));
        assert_eq!(store.list("a").unwrap(), ["x.bin", "y.bin"]);
        assert!(
            dir.path().join("a/y.bin").is_file(),
            "today's layout on disk"
        );
        store.delete("a/x.bin").unwrap();
        store.delete("a/x.bin").unwrap();
        assert_eq!(store.list("a").unwrap(), ["y.bin"]);
        assert_eq!(store.list("none").unwrap(), Vec::<String>::new());
    }

    #[test]
    fn unknown_schemes_are_refused_naming_the_built_in_ones() {
        let e = Store::open("ftp://host/run").unwrap_err().to_string();
        assert!(
            e.contains("unknown scheme ftp://") && e.contains(SCHEMES),
            "{e}"
        );
    }
}
