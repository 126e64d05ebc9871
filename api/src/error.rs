//! Errors: the study-spec error every parser returns, and the problem body every
//! REST error answer carries (RFC 9457 `application/problem+json`: `type`, `title`,
//! `status`, `detail`, with the extensions `code` and `field`).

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

    /// The error body a REST endpoint sends for this error (422, code
    /// `invalid_study`).
    pub fn to_body(&self) -> ErrorBody {
        ErrorBody::new(
            422,
            codes::INVALID_STUDY,
            self.to_string(),
            self.field.clone(),
        )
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

/// Machine-readable error codes of [`ErrorBody::code`]. Strings, not an enum, so
/// that a client keeps working when the server adds a code.
pub mod codes {
    /// The study specification is invalid (422).
    pub const INVALID_STUDY: &str = "invalid_study";
    /// The request body is not valid JSON or has the wrong shape (400).
    pub const BAD_REQUEST: &str = "bad_request";
    /// Missing or wrong bearer token (401).
    pub const UNAUTHORIZED: &str = "unauthorized";
    /// The token is valid but its role does not allow the request (403).
    pub const FORBIDDEN: &str = "forbidden";
    /// No such study, design, job or lease (404).
    pub const NOT_FOUND: &str = "not_found";
    /// The route exists but not with this method (405).
    pub const METHOD_NOT_ALLOWED: &str = "method_not_allowed";
    /// The state does not allow the request, e.g. cancelling a finished study (409).
    pub const CONFLICT: &str = "conflict";
    /// The lease has expired or belongs to another worker (410).
    pub const LEASE_EXPIRED: &str = "lease_expired";
    /// The request body is larger than the route takes (413).
    pub const PAYLOAD_TOO_LARGE: &str = "payload_too_large";
    /// The request target is longer than the coordinator reads (414).
    pub const URI_TOO_LONG: &str = "uri_too_long";
    /// The body's media type is not one the route takes (415).
    pub const UNSUPPORTED_MEDIA_TYPE: &str = "unsupported_media_type";
    /// A job's output does not have its stage's shape: counted as a failed attempt
    /// of the job (422).
    pub const INVALID_OUTPUT: &str = "invalid_output";
    /// The request head has too many or too large header fields (431).
    pub const HEADERS_TOO_LARGE: &str = "headers_too_large";
    /// The request did not arrive in time (408).
    pub const REQUEST_TIMEOUT: &str = "request_timeout";
    /// Something failed inside the server; the message leaks nothing internal (500).
    pub const INTERNAL: &str = "internal";
    /// Every connection is serving a request; retry shortly (503).
    pub const OVERLOADED: &str = "overloaded";
    /// The coordinator's disk is full: nothing of the request was stored; retry
    /// once space is freed (507).
    pub const STORAGE_FULL: &str = "storage_full";

    /// The short, fixed summary of the problem a code names (RFC 9457 `title`).
    pub fn title(code: &str) -> &'static str {
        match code {
            INVALID_STUDY => "invalid study",
            BAD_REQUEST => "bad request",
            UNAUTHORIZED => "unauthorized",
            FORBIDDEN => "forbidden",
            NOT_FOUND => "not found",
            METHOD_NOT_ALLOWED => "method not allowed",
            CONFLICT => "conflict",
            LEASE_EXPIRED => "lease expired",
            PAYLOAD_TOO_LARGE => "payload too large",
            URI_TOO_LONG => "URI too long",
            UNSUPPORTED_MEDIA_TYPE => "unsupported media type",
            INVALID_OUTPUT => "invalid job output",
            HEADERS_TOO_LARGE => "request header fields too large",
            REQUEST_TIMEOUT => "request timeout",
            INTERNAL => "internal error",
            OVERLOADED => "overloaded",
            STORAGE_FULL => "storage full",
            _ => "error",
        }
    }
}

/// The media type of every error answer (RFC 9457).
pub const PROBLEM_JSON: &str = "application/problem+json";

/// The prefix of every problem `type`: a tag URI (RFC 4151), which names the
/// problem without pretending to be a page one could fetch; the code follows it.
pub const PROBLEM_TYPE_PREFIX: &str = "tag:rotor-design,2026:problem:";

/// The body of every error answer: an RFC 9457 problem details object
/// (`application/problem+json`) with two extension members, `code` (one of
/// [`codes`]) and `field` (the path of the offending value, when there is one).
///
/// ```json
/// {"type": "tag:rotor-design,2026:problem:invalid_study", "title": "invalid study",
///  "status": 422, "detail": "rotor.blades: must be 2 to 8, got 1",
///  "code": "invalid_study", "field": "rotor.blades"}
/// ```
///
/// Unknown members are ignored when reading, as RFC 9457 asks of clients.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(utoipa::ToSchema))]
pub struct ErrorBody {
    /// The problem type: [`PROBLEM_TYPE_PREFIX`] followed by the code.
    #[serde(rename = "type")]
    pub problem_type: String,
    /// A short summary of the problem type, the same for every occurrence.
    pub title: String,
    /// The HTTP status code of the answer.
    pub status: u16,
    /// What went wrong this time, for a person.
    pub detail: String,
    /// One of [`codes`], for a program.
    pub code: String,
    /// Path of the offending field of the request (`rotor.blades`, `max_jobs`,
    /// `Content-Length`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
}

impl ErrorBody {
    /// A problem body: HTTP `status`, one of [`codes`], the detail and the field.
    pub fn new(
        status: u16,
        code: impl Into<String>,
        detail: impl Into<String>,
        field: Option<String>,
    ) -> Self {
        let code = code.into();
        Self {
            problem_type: format!("{PROBLEM_TYPE_PREFIX}{code}"),
            title: codes::title(&code).to_string(),
            status,
            detail: detail.into(),
            code,
            field,
        }
    }
}

impl From<&SpecError> for ErrorBody {
    fn from(e: &SpecError) -> Self {
        e.to_body()
    }
}
