//! Errors: the study-spec error every parser returns, and the JSON error body every
//! REST endpoint sends (`{"error": {"code", "message", "field"}}`).

use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a study specification was rejected.
///
/// `field` is the path of the offending value in the study (`rotor.blades`,
/// `design_variables[1].bounds`), `message` says what is wrong and what is allowed,
/// `line` is the 1-based line of a TOML study file where the parser knows it (always
/// for syntax errors).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct SpecError {
    /// Path of the offending field, `None` for errors of the document as a whole
    /// (syntax errors, empty input).
    pub field: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
    /// 1-based line in the TOML source, where known.
    pub line: Option<usize>,
}

impl SpecError {
    /// An error at `field` (a path such as `optimizer.move_limits.relative`).
    pub fn at(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: Some(field.into()),
            message: message.into(),
            line: None,
        }
    }

    /// An error of the whole document.
    pub fn document(message: impl Into<String>) -> Self {
        Self {
            field: None,
            message: message.into(),
            line: None,
        }
    }

    /// The error body a REST endpoint sends for this error (code `invalid_study`).
    pub fn to_body(&self) -> ErrorBody {
        ErrorBody::new(codes::INVALID_STUDY, self.to_string(), self.field.clone())
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        match &self.field {
            Some(field) if !field.is_empty() => write!(f, "{field}: {}", self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

/// Machine-readable error codes of [`ErrorDetail::code`]. Strings, not an enum, so
/// that a client keeps working when the server adds a code.
pub mod codes {
    /// The study specification is invalid (422).
    pub const INVALID_STUDY: &str = "invalid_study";
    /// The request body is not valid JSON or has the wrong shape (400).
    pub const BAD_REQUEST: &str = "bad_request";
    /// Missing or wrong bearer token (401).
    pub const UNAUTHORIZED: &str = "unauthorized";
    /// No such study, design, job or lease (404).
    pub const NOT_FOUND: &str = "not_found";
    /// The state does not allow the request, e.g. cancelling a finished study (409).
    pub const CONFLICT: &str = "conflict";
    /// The lease has expired or belongs to another worker (410).
    pub const LEASE_EXPIRED: &str = "lease_expired";
    /// Something failed inside the server; the message leaks nothing internal (500).
    pub const INTERNAL: &str = "internal";
    /// The coordinator's disk is full: nothing of the request was stored; retry
    /// once space is freed (507).
    pub const STORAGE_FULL: &str = "storage_full";
    /// Every connection is serving a request; retry shortly (503).
    pub const OVERLOADED: &str = "overloaded";
}

/// The JSON body of every error response: `{"error": {"code", "message", "field"}}`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ErrorBody {
    /// The error itself.
    pub error: ErrorDetail,
}

/// Code, human message and (for validation errors) the field path.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ErrorDetail {
    /// One of [`codes`].
    pub code: String,
    /// What went wrong, for a person.
    pub message: String,
    /// Path of the offending field of the request body, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
}

impl ErrorBody {
    /// An error body from its three parts.
    pub fn new(code: impl Into<String>, message: impl Into<String>, field: Option<String>) -> Self {
        Self {
            error: ErrorDetail {
                code: code.into(),
                message: message.into(),
                field,
            },
        }
    }
}

impl From<&SpecError> for ErrorBody {
    fn from(e: &SpecError) -> Self {
        e.to_body()
    }
}
