//! hyper's own answers to request heads it cannot parse, rewritten as problem
//! bodies.
//!
//! A request line or header that does not parse (400), a request target longer
//! than hyper reads (414) or a head with too many or too large header fields
//! (431) never reaches the router: hyper answers it itself, with an empty body,
//! and closes the connection. [`ProblemHeads`] wraps a connection's socket and
//! replaces exactly those answers — a status line of 400, 414 or 431 with
//! `content-length: 0` and no `content-type`, which no answer of the router has
//! (every error of the router carries a problem body) — with the same status and
//! an `application/problem+json` body. Every other byte passes through untouched.

use std::io;
use std::pin::Pin;
use std::task::{Context, Poll, ready};

use rotor_api::error::codes;
use rotor_api::{ErrorBody, PROBLEM_JSON};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

/// The most header fields hyper reads in a request head (its default).
pub const MAX_HEADERS: usize = 100;

/// The longest request target hyper reads, in bytes (its fixed limit).
pub const MAX_URI_BYTES: usize = u16::MAX as usize - 1;

/// A socket whose hyper-generated parse-error answers get problem bodies.
pub struct ProblemHeads<S> {
    inner: S,
    /// The rest of a replacement answer not yet written.
    pending: Vec<u8>,
    /// How many bytes of hyper's own answer the replacement stands for.
    claimed: usize,
}

impl<S> ProblemHeads<S> {
    /// Wraps `inner`.
    pub fn new(inner: S) -> Self {
        Self {
            inner,
            pending: Vec::new(),
            claimed: 0,
        }
    }
}

/// The replacement for `head` when it is one of hyper's automatic parse-error
/// answers: the same status line, a problem body, `connection: close`.
pub fn replacement(head: &[u8]) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(head).ok()?;
    if !text.ends_with("\r\n\r\n") {
        return None;
    }
    let (status, code, detail) = if text.starts_with("HTTP/1.1 400 ") {
        (
            400,
            codes::BAD_REQUEST,
            "the request head could not be parsed (its request line, a header field or the HTTP version)".to_string(),
        )
    } else if text.starts_with("HTTP/1.1 414 ") {
        (
            414,
            codes::URI_TOO_LONG,
            format!("the request target is longer than {MAX_URI_BYTES} bytes"),
        )
    } else if text.starts_with("HTTP/1.1 431 ") {
        (
            431,
            codes::HEADERS_TOO_LARGE,
            format!(
                "the request head has more than {MAX_HEADERS} header fields or is larger than the coordinator reads"
            ),
        )
    } else {
        return None;
    };
    let lower = text.to_ascii_lowercase();
    if !lower.contains("\r\ncontent-length: 0\r\n") || lower.contains("\r\ncontent-type:") {
        return None;
    }
    let status_line = &text[..text.find("\r\n")?];
    let body = serde_json::to_vec(&ErrorBody::new(status, code, detail, None)).ok()?;
    let mut out = format!(
        "{status_line}\r\ncontent-type: {PROBLEM_JSON}\r\ncontent-length: {}\r\nconnection: close\r\n\r\n",
        body.len()
    )
    .into_bytes();
    out.extend_from_slice(&body);
    Some(out)
}

impl<S: AsyncWrite + Unpin> ProblemHeads<S> {
    /// Writes the rest of a replacement, if any.
    fn flush_pending(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        while !self.pending.is_empty() {
            let n = ready!(Pin::new(&mut self.inner).poll_write(cx, &self.pending))?;
            if n == 0 {
                return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
            }
            self.pending.drain(..n);
        }
        Poll::Ready(Ok(()))
    }

    /// Writes `buf` or its replacement; `Some` when a replacement is (being)
    /// written, with the number of `buf`'s bytes it accounts for.
    fn poll_replaced(
        &mut self,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Option<Poll<io::Result<usize>>> {
        if self.pending.is_empty() {
            self.pending = replacement(buf)?;
            self.claimed = buf.len();
        }
        Some(match self.flush_pending(cx) {
            Poll::Ready(Ok(())) => Poll::Ready(Ok(self.claimed)),
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => Poll::Pending,
        })
    }
}

impl<S: AsyncRead + Unpin> AsyncRead for ProblemHeads<S> {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_read(cx, buf)
    }
}

impl<S: AsyncWrite + Unpin> AsyncWrite for ProblemHeads<S> {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        match this.poll_replaced(cx, buf) {
            Some(p) => p,
            None => Pin::new(&mut this.inner).poll_write(cx, buf),
        }
    }

    fn poll_write_vectored(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        let first = bufs.iter().find(|b| !b.is_empty()).map(|b| &**b);
        match first.and_then(|f| this.poll_replaced(cx, f)) {
            Some(p) => p,
            None => Pin::new(&mut this.inner).poll_write_vectored(cx, bufs),
        }
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        ready!(this.flush_pending(cx))?;
        Pin::new(&mut this.inner).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        ready!(this.flush_pending(cx))?;
        Pin::new(&mut this.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_hypers_empty_parse_error_answers_are_replaced() {
        let hyper_431 = b"HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\ndate: Thu, 17 Dec 2026 20:00:00 GMT\r\n\r\n";
        let out = String::from_utf8(replacement(hyper_431).unwrap()).unwrap();
        let (head, body) = out.split_once("\r\n\r\n").unwrap();
        assert!(head.starts_with("HTTP/1.1 431 Request Header Fields Too Large\r\n"));
        assert!(head.contains("content-type: application/problem+json"));
        assert!(head.contains(&format!("content-length: {}", body.len())));
        let b: ErrorBody = serde_json::from_str(body).unwrap();
        assert_eq!((b.status, b.code.as_str()), (431, codes::HEADERS_TOO_LARGE));
        for status in ["400 Bad Request", "414 URI Too Long"] {
            let h = format!("HTTP/1.1 {status}\r\ncontent-length: 0\r\n\r\n");
            assert!(replacement(h.as_bytes()).is_some(), "{status}");
        }
        // The router's answers: a body, a content type, another status, or a head
        // not yet complete in this write.
        for other in [
            "HTTP/1.1 400 Bad Request\r\ncontent-type: application/problem+json\r\ncontent-length: 120\r\n\r\n",
            "HTTP/1.1 400 Bad Request\r\ncontent-length: 10\r\n\r\n",
            "HTTP/1.1 404 Not Found\r\ncontent-length: 0\r\n\r\n",
            "HTTP/1.1 200 OK\r\ncontent-length: 0\r\n\r\n",
            "HTTP/1.1 431 Request Header Fields Too Large\r\ncontent-length: 0\r\n",
        ] {
            assert!(replacement(other.as_bytes()).is_none(), "{other}");
        }
    }
}
