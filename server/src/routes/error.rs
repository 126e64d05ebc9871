//! Errors as RFC 9457 problem details (`application/problem+json`: `type`, `title`,
//! `status`, `detail`, and our `code` and `field`) with the right status, a body
//! extractor whose every rejection is such an error, and the layer that turns
//! every other error answer (axum's own rejections) into one.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use rotor_api::error::codes;
use rotor_api::{ErrorBody, PROBLEM_JSON, SpecError};
use serde::de::DeserializeOwned;

use crate::scheduler::SchedError;

/// An error response.
#[derive(Debug)]
pub struct ApiError {
    pub status: StatusCode,
    pub body: Box<ErrorBody>,
}

impl ApiError {
    pub fn new(status: StatusCode, code: &str, message: impl Into<String>) -> Self {
        Self {
            status,
            body: Box::new(ErrorBody::new(status.as_u16(), code, message, None)),
        }
    }

    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.body.field = Some(field.into());
        self
    }

    pub fn not_found(message: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, codes::NOT_FOUND, message)
    }

    pub fn bad_request(message: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, codes::BAD_REQUEST, message)
    }

    pub fn unauthorized(message: impl Into<String>) -> Self {
        Self::new(StatusCode::UNAUTHORIZED, codes::UNAUTHORIZED, message)
    }

    /// A failure inside the server: logged here, and the client learns nothing of it.
    pub fn internal(detail: impl std::fmt::Display) -> Self {
        tracing::error!(error = %detail, "internal error");
        Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            codes::INTERNAL,
            "internal error; the coordinator's log has the details",
        )
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        problem_response(&self.body)
    }
}

/// The answer carrying `body`: its status, `application/problem+json`.
pub fn problem_response(body: &ErrorBody) -> Response {
    let status = StatusCode::from_u16(body.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    let text = serde_json::to_vec(body).unwrap_or_default();
    let mut r = (status, text).into_response();
    r.headers_mut().insert(
        axum::http::header::CONTENT_TYPE,
        axum::http::HeaderValue::from_static(PROBLEM_JSON),
    );
    r
}

impl From<SpecError> for ApiError {
    fn from(e: SpecError) -> Self {
        Self {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            body: Box::new(e.to_body()),
        }
    }
}

impl From<SchedError> for ApiError {
    fn from(e: SchedError) -> Self {
        match e {
            SchedError::NotFound(m) => Self::not_found(m),
            SchedError::LeaseGone(m) => Self::new(StatusCode::GONE, codes::LEASE_EXPIRED, m),
            SchedError::Conflict(m) => Self::new(StatusCode::CONFLICT, codes::CONFLICT, m),
            SchedError::InvalidOutput(m) => {
                Self::new(StatusCode::UNPROCESSABLE_ENTITY, codes::INVALID_OUTPUT, m)
                    .with_field("output")
            }
            SchedError::BadRequest { field, message } => {
                Self::bad_request(message).with_field(field)
            }
            SchedError::Store(e) => Self::from(e),
            SchedError::Internal(m) => Self::internal(m),
        }
    }
}

/// Whether the database failed for want of disk space: SQLITE_FULL (13), or an
/// I/O error whose cause is ENOSPC/EDQUOT.
pub fn is_storage_full(e: &sqlx::Error) -> bool {
    match e {
        sqlx::Error::Database(d) => d.code().is_some_and(|c| c == "13"),
        sqlx::Error::Io(io) => matches!(io.raw_os_error(), Some(libc::ENOSPC | libc::EDQUOT)),
        _ => false,
    }
}

impl From<sqlx::Error> for ApiError {
    fn from(e: sqlx::Error) -> Self {
        if is_storage_full(&e) {
            tracing::error!(error = %e, "the database's disk is full");
            return Self::new(
                StatusCode::INSUFFICIENT_STORAGE,
                codes::STORAGE_FULL,
                "the coordinator's disk is full: nothing of this request was stored; retry once space is freed",
            );
        }
        Self::internal(e)
    }
}

impl From<serde_json::Error> for ApiError {
    fn from(e: serde_json::Error) -> Self {
        Self::internal(e)
    }
}

/// The raw request body within the size limit (413 as JSON beyond it).
pub struct RawBody(pub Bytes);

impl<S: Send + Sync> FromRequest<S> for RawBody {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        match Bytes::from_request(req, state).await {
            Ok(b) => Ok(RawBody(b)),
            Err(e) if e.status() == StatusCode::PAYLOAD_TOO_LARGE => Err(ApiError::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                codes::PAYLOAD_TOO_LARGE,
                "the request body is larger than the coordinator accepts",
            )),
            Err(_) => Err(ApiError::bad_request("the request body could not be read")),
        }
    }
}

/// A JSON body of type `T`: malformed JSON and wrong shapes are 400 with the path of
/// the offending field.
pub struct JsonBody<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for JsonBody<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        let RawBody(bytes) = RawBody::from_request(req, state).await?;
        parse_json(&bytes).map(JsonBody)
    }
}

/// Parses `bytes` as `T`; errors name the field path.
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let what = if inner.is_syntax() || inner.is_eof() {
            "malformed JSON"
        } else {
            "the request body has the wrong shape"
        };
        let err = ApiError::bad_request(format!("{what}: {inner}"));
        if path.is_empty() || path == "." || path == "?" {
            err
        } else {
            err.with_field(path)
        }
    })?;
    de.end()
        .map_err(|e| ApiError::bad_request(format!("malformed JSON: {e}")))?;
    Ok(value)
}

/// Turns an error answer that is not a problem body (axum's own rejections of a
/// path that does not decode, a malformed or duplicated query parameter, an
/// unsupported media type, a body that timed out) into one, keeping its status and
/// its text as the detail. Problem answers pass untouched.
pub async fn json_errors(r: Response) -> Response {
    let status = r.status();
    let is_problem = r
        .headers()
        .get(axum::http::header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with(PROBLEM_JSON));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return r;
    }
    let (_, body) = r.into_parts();
    let text = axum::body::to_bytes(body, 16 * 1024)
        .await
        .map(|b| String::from_utf8_lossy(&b).trim().to_string())
        .unwrap_or_default();
    let code = match status {
        StatusCode::BAD_REQUEST => codes::BAD_REQUEST,
        StatusCode::NOT_FOUND => codes::NOT_FOUND,
        StatusCode::UNAUTHORIZED => codes::UNAUTHORIZED,
        StatusCode::FORBIDDEN => codes::FORBIDDEN,
        StatusCode::METHOD_NOT_ALLOWED => codes::METHOD_NOT_ALLOWED,
        StatusCode::CONFLICT => codes::CONFLICT,
        StatusCode::PAYLOAD_TOO_LARGE => codes::PAYLOAD_TOO_LARGE,
        StatusCode::URI_TOO_LONG => codes::URI_TOO_LONG,
        StatusCode::UNSUPPORTED_MEDIA_TYPE => codes::UNSUPPORTED_MEDIA_TYPE,
        StatusCode::REQUEST_HEADER_FIELDS_TOO_LARGE => codes::HEADERS_TOO_LARGE,
        StatusCode::REQUEST_TIMEOUT => codes::REQUEST_TIMEOUT,
        StatusCode::SERVICE_UNAVAILABLE => codes::OVERLOADED,
        StatusCode::INSUFFICIENT_STORAGE => codes::STORAGE_FULL,
        s if s.is_server_error() => codes::INTERNAL,
        _ => codes::BAD_REQUEST,
    };
    let message = if status.is_server_error() || text.is_empty() {
        status.canonical_reason().unwrap_or("error").to_lowercase()
    } else {
        text
    };
    ApiError::new(status, code, message).into_response()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotor_api::LeaseRequest;

    #[test]
    fn body_errors_say_what_and_where() {
        let e = parse_json::<LeaseRequest>(b"{\"worker_id\": ").unwrap_err();
        assert_eq!(e.status, StatusCode::BAD_REQUEST);
        assert_eq!(e.body.code, codes::BAD_REQUEST);
        assert!(e.body.detail.starts_with("malformed JSON"), "{:?}", e.body);
        let e = parse_json::<LeaseRequest>(br#"{"worker_id": "w", "kinds": ["fly"]}"#).unwrap_err();
        assert_eq!(e.body.field.as_deref(), Some("kinds[0]"));
        assert!(e.body.detail.contains("wrong shape"));
        let e = parse_json::<LeaseRequest>(br#"{"worker_id": "w"} trailing"#).unwrap_err();
        assert!(e.body.detail.starts_with("malformed JSON"));
        let ok = parse_json::<LeaseRequest>(br#"{"worker_id": "w"}"#).unwrap();
        assert_eq!(ok.worker_id.0, "w");
    }

    #[test]
    fn internal_errors_leak_nothing() {
        let e = ApiError::from(SchedError::Internal("table jobs has no column x".into()));
        assert_eq!(e.status, StatusCode::INTERNAL_SERVER_ERROR);
        assert!(!e.body.detail.contains("jobs"));
        let e = ApiError::from(SchedError::LeaseGone("gone".into()));
        assert_eq!(
            (e.status, e.body.code.as_str()),
            (StatusCode::GONE, codes::LEASE_EXPIRED)
        );
    }
}
