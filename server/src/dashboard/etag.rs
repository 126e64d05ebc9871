//! Entity tags on GET answers: a hash of the body as a strong `ETag`, and `304 Not
//! Modified` when the request's `If-None-Match` names it. The dashboard polls
//! with it; any client may.

use axum::body::Body;
use axum::extract::Request;
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

/// Largest body that gets a tag (bytes); larger answers pass untagged.
const MAX_TAGGED: usize = 64 << 20;

/// The entity tag of `body`: 64-bit FNV-1a in hex, quoted.
pub fn tag_of(body: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in body {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("\"{h:016x}\"")
}

/// Whether `If-None-Match` in `headers` matches `tag` (`*`, or one of a list;
/// weak comparison, RFC 9110 §13.1.2).
pub fn none_match(headers: &HeaderMap, tag: &str) -> bool {
    headers
        .get_all(header::IF_NONE_MATCH)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .map(|t| t.trim().trim_start_matches("W/"))
        .any(|t| t == "*" || t == tag)
}

/// The answer for a body with tag `tag`: `304` with the tag when `headers`
/// already hold it, else `ok` with the tag set.
pub fn conditional(headers: &HeaderMap, tag: &str, ok: Response) -> Response {
    let value = HeaderValue::from_str(tag).expect("a hex tag is a header value");
    if none_match(headers, tag) {
        return (StatusCode::NOT_MODIFIED, [(header::ETAG, value)]).into_response();
    }
    let mut ok = ok;
    ok.headers_mut().insert(header::ETAG, value);
    ok
}

/// Middleware: tags every successful GET answer by its body and answers `304`
/// to a matching `If-None-Match`. `Cache-Control: no-cache` makes browsers ask
/// again each time instead of reusing a stale answer.
pub async fn etag(req: Request, next: Next) -> Response {
    if req.method() != Method::GET {
        return next.run(req).await;
    }
    let headers = req.headers().clone();
    let r = next.run(req).await;
    if r.status() != StatusCode::OK || r.headers().contains_key(header::ETAG) {
        return r;
    }
    let (mut parts, body) = r.into_parts();
    let Ok(bytes) = axum::body::to_bytes(body, MAX_TAGGED).await else {
        // Too large or broken: the body is gone, so say so.
        return StatusCode::INTERNAL_SERVER_ERROR.into_response();
    };
    let tag = tag_of(&bytes);
    parts
        .headers
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    conditional(
        &headers,
        &tag,
        Response::from_parts(parts, Body::from(bytes)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_differ_and_match() {
        let a = tag_of(b"{\"x\":1}");
        assert_ne!(a, tag_of(b"{\"x\":2}"));
        assert!(a.starts_with('"') && a.ends_with('"') && a.len() == 18);
        let mut h = HeaderMap::new();
        assert!(!none_match(&h, &a));
        h.insert(
            header::IF_NONE_MATCH,
            HeaderValue::from_str(&format!("\"0\", W/{a}")).unwrap(),
        );
        assert!(none_match(&h, &a));
        h.insert(header::IF_NONE_MATCH, HeaderValue::from_static("*"));
        assert!(none_match(&h, "\"anything\""));
    }
}
