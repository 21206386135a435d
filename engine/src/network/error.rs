//! The network's error type.

/// A network error with a one-line message fit for a person: a mismatched or corrupt checkpoint,
/// a malformed batch, a bad configuration.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct NetError(pub String);
