//! The object store a scaled-out run lives in, addressed by URL: a plain path or `file://` (the
//! local filesystem) or `s3://bucket/prefix` (AWS S3, MinIO, any S3-compatible store; endpoint
//! and credentials from the usual `AWS_*` variables), through the `object_store` crate.
//!
//! `object_store` is async; a [`Store`] owns a small runtime and offers blocking calls, so the
//! roles stay synchronous. Objects are put whole, so a reader never sees half of one. A call
//! that fails for a reason that may pass (the server stopped, the network down) is retried with
//! exponential backoff until [`Store::outage`] has passed, so a role outlives a store restart.

use std::sync::Arc;
use std::time::{Duration, Instant};

use object_store::path::Path as Key;
use object_store::{ObjectStore, ObjectStoreExt, PutPayload};

/// The URL schemes this build reads.
pub const SCHEMES: &str = "a path, file://, s3://";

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

/// A run's store: objects under one prefix of one bucket or folder.
pub struct Store {
    url: String,
    inner: Arc<dyn ObjectStore>,
    prefix: Key,
    runtime: tokio::runtime::Runtime,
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
    /// Opens the store at `url`, configured from the process's `AWS_*` variables; a plain
    /// path or `file://` folder is created if missing.
    pub fn open(url: &str) -> Result<Store, StoreError> {
        Store::open_with(url, std::env::vars())
    }

    /// Opens the store at `url` configured by `vars` (`AWS_ENDPOINT`, `AWS_ACCESS_KEY_ID`,
    /// ...; others are ignored).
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
            Some(("s3", rest)) => {
                let (bucket, prefix) = rest.split_once('/').unwrap_or((rest, ""));
                if bucket.is_empty() {
                    return Err(bad("no bucket".into()));
                }
                let settings = vars.into_iter().filter_map(|(k, v)| {
                    let key = k.starts_with("AWS_").then(|| k.to_ascii_lowercase())?;
                    Some((key.parse().ok()?, v))
                });
                let builder = settings.fold(
                    object_store::aws::AmazonS3Builder::new(),
                    |builder, (key, value)| builder.with_config(key, value),
                );
                let s3 = builder
                    .with_bucket_name(bucket)
                    .with_retry(object_store::RetryConfig {
                        max_retries: 3,
                        retry_timeout: Duration::from_secs(10),
                        ..Default::default()
                    })
                    .build()
                    .map_err(|e| bad(one_line(&e)))?;
                let prefix =
                    Key::parse(prefix.trim_end_matches('/')).map_err(|e| bad(one_line(&e)))?;
                (Arc::new(s3), prefix)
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
            outage: Duration::from_secs(15 * 60),
        })
    }

    /// The URL it was opened with.
    pub fn url(&self) -> &str {
        &self.url
    }

    /// Writes `bytes` as the whole object `key`, replacing any.
    pub fn put(&self, key: &str, bytes: Vec<u8>) -> Result<(), StoreError> {
        let payload = PutPayload::from(bytes);
        self.call(key, |store, path| {
            let payload = payload.clone();
            async move { store.put(&path, payload).await.map(|_| ()) }
        })
    }

    /// The object `key`, `None` when there is none.
    pub fn get(&self, key: &str) -> Result<Option<Vec<u8>>, StoreError> {
        let got = self.call(key, |store, path| async move {
            match store.get(&path).await {
                Ok(result) => result.bytes().await.map(|b| Some(b.to_vec())),
                Err(object_store::Error::NotFound { .. }) => Ok(None),
                Err(e) => Err(e),
            }
        })?;
        Ok(got)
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

/// Errors retrying cannot fix: a bad request, credentials or permissions.
fn is_permanent(e: &object_store::Error) -> bool {
    use object_store::Error as E;
    matches!(
        e,
        E::InvalidPath { .. }
            | E::NotSupported { .. }
            | E::NotImplemented { .. }
            | E::PermissionDenied { .. }
            | E::Unauthenticated { .. }
            | E::UnknownConfigurationKey { .. }
    )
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
