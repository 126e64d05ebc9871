//! A typed blocking HTTP client of the coordinator (feature `client`), for workers
//! and the command line.

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::time::Duration;

use crate::error::ErrorBody;
use crate::jobs::{
    CompletionAnswer, Heartbeat, JobFailure, JobResult, Lease, LeaseBatch, LeaseRenewal,
    LeaseRequest,
};
use crate::study::StudySpec;
use crate::views::{DesignView, StudySummary};

/// What went wrong talking to the coordinator.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// The coordinator answered with an error status.
    #[error("HTTP {status}: {message}")]
    Status {
        /// HTTP status code.
        status: u16,
        /// The error body's message (or the raw body).
        message: String,
        /// The error body, when it was one.
        body: Option<Box<ErrorBody>>,
    },
    /// No answer (connection refused, reset, timeout): worth retrying later.
    #[error("coordinator unreachable: {0}")]
    Transport(String),
    /// An answer that is not what the protocol says.
    #[error("unexpected answer: {0}")]
    Decode(String),
}

impl ClientError {
    /// Whether the coordinator could not be reached (so a retry may succeed).
    pub fn is_transport(&self) -> bool {
        matches!(self, ClientError::Transport(_))
    }

    /// The HTTP status of an error answer.
    pub fn status(&self) -> Option<u16> {
        match self {
            ClientError::Status { status, .. } => Some(*status),
            _ => None,
        }
    }

    /// The error code of an error answer (`rotor_api::error::codes`).
    pub fn code(&self) -> Option<&str> {
        match self {
            ClientError::Status { body: Some(b), .. } => Some(&b.code),
            _ => None,
        }
    }
}

/// A key no other submission uses: this process, the time and a counter.
fn fresh_key() -> String {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or_default();
    format!(
        "rotor-{:x}-{t:x}-{:x}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    )
}

/// The coordinator's client.
#[derive(Clone)]
pub struct Client {
    agent: ureq::Agent,
    base: String,
    token: Option<String>,
}

impl Client {
    /// A client of the coordinator at `base` (e.g. `http://127.0.0.1:8750`).
    pub fn new(base: &str, token: Option<String>) -> Self {
        let agent: ureq::Agent = ureq::Agent::config_builder()
            .http_status_as_error(false)
            .timeout_global(Some(Duration::from_secs(60)))
            .build()
            .into();
        Self {
            agent,
            base: base.trim_end_matches('/').to_string(),
            token,
        }
    }

    fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    fn auth<B>(&self, r: ureq::RequestBuilder<B>) -> ureq::RequestBuilder<B> {
        match &self.token {
            Some(t) => r.header("Authorization", format!("Bearer {t}")),
            None => r,
        }
    }

    fn answer(
        r: Result<ureq::http::Response<ureq::Body>, ureq::Error>,
    ) -> Result<Option<String>, ClientError> {
        let mut resp = r.map_err(|e| ClientError::Transport(e.to_string()))?;
        let status = resp.status().as_u16();
        if status == 204 {
            return Ok(None);
        }
        let text = resp
            .body_mut()
            .with_config()
            .limit(256 << 20)
            .read_to_string()
            .map_err(|e| ClientError::Transport(e.to_string()))?;
        if (200..300).contains(&status) {
            return Ok(Some(text));
        }
        let body: Option<Box<ErrorBody>> = serde_json::from_str(&text).ok();
        let message = body.as_ref().map(|b| b.detail.clone()).unwrap_or(text);
        Err(ClientError::Status {
            status,
            message,
            body,
        })
    }

    fn decode<T: DeserializeOwned>(text: Option<String>) -> Result<T, ClientError> {
        let text = text.ok_or_else(|| ClientError::Decode("empty answer".into()))?;
        serde_json::from_str(&text).map_err(|e| ClientError::Decode(e.to_string()))
    }

    /// GET `path`; retried once when the transport fails (a pooled connection the
    /// server had closed), which is safe for a GET.
    fn get(&self, path: &str) -> Result<Option<String>, ClientError> {
        match Self::answer(self.auth(self.agent.get(self.url(path))).call()) {
            Err(e) if e.is_transport() => {
                Self::answer(self.auth(self.agent.get(self.url(path))).call())
            }
            r => r,
        }
    }

    /// GET `path` as JSON.
    pub fn get_json<T: DeserializeOwned>(&self, path: &str) -> Result<T, ClientError> {
        Self::decode(self.get(path)?)
    }

    /// GET `path` as text.
    pub fn get_text(&self, path: &str) -> Result<String, ClientError> {
        self.get(path)?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }

    /// POST `body` (raw JSON text) to `path`.
    pub fn post_raw(&self, path: &str, body: &str) -> Result<Option<String>, ClientError> {
        let r = self
            .auth(self.agent.post(self.url(path)))
            .header("Content-Type", "application/json")
            .send(body);
        Self::answer(r)
    }

    fn post<B: Serialize, T: DeserializeOwned>(
        &self,
        path: &str,
        body: &B,
    ) -> Result<Option<T>, ClientError> {
        let text = serde_json::to_string(body).map_err(|e| ClientError::Decode(e.to_string()))?;
        match self.post_raw(path, &text)? {
            Some(t) => serde_json::from_str(&t)
                .map(Some)
                .map_err(|e| ClientError::Decode(e.to_string())),
            None => Ok(None),
        }
    }

    /// Submits a study; returns its status (with its id). The request carries a
    /// fresh `Idempotency-Key` and is retried with it (up to 4 attempts) when the
    /// coordinator cannot be reached or answers 503/507: a retry after a lost
    /// answer returns the study the first attempt created, never a duplicate.
    pub fn create_study(&self, spec: &StudySpec) -> Result<StudySummary, ClientError> {
        let key = fresh_key();
        let mut attempt = 0;
        loop {
            attempt += 1;
            match self.create_study_with_key(spec, &key) {
                Err(e)
                    if attempt < 4
                        && (e.is_transport() || matches!(e.status(), Some(503 | 507))) =>
                {
                    std::thread::sleep(Duration::from_millis(200 * attempt));
                }
                r => return r,
            }
        }
    }

    /// Submits a study under the caller's `Idempotency-Key` (200 with the earlier
    /// study if the key was used before with the same spec; 409 with another).
    pub fn create_study_with_key(
        &self,
        spec: &StudySpec,
        key: &str,
    ) -> Result<StudySummary, ClientError> {
        let text = serde_json::to_string(spec).map_err(|e| ClientError::Decode(e.to_string()))?;
        let r = self
            .auth(self.agent.post(self.url("/v1/studies")))
            .header("Content-Type", "application/json")
            .header("Idempotency-Key", key)
            .send(&text);
        let t = Self::answer(r)?.ok_or_else(|| ClientError::Decode("empty answer".into()))?;
        serde_json::from_str(&t).map_err(|e| ClientError::Decode(e.to_string()))
    }

    /// A study's status.
    pub fn study(&self, id: &str) -> Result<StudySummary, ClientError> {
        self.get_json(&format!("/v1/studies/{id}"))
    }

    /// A study's designs, by index.
    pub fn designs(&self, id: &str) -> Result<Vec<DesignView>, ClientError> {
        self.get_json(&format!("/v1/studies/{id}/designs"))
    }

    /// Cancels a study.
    pub fn cancel(&self, id: &str) -> Result<StudySummary, ClientError> {
        self.post(&format!("/v1/studies/{id}/cancel"), &serde_json::json!({}))?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }

    /// Clears a study's analysis pin (admin: the main token).
    pub fn unpin(&self, id: &str) -> Result<crate::views::UnpinAnswer, ClientError> {
        self.post(&format!("/v1/studies/{id}/unpin"), &serde_json::json!({}))?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }

    /// Asks for a job, waiting up to `wait` on the coordinator; `None` when none came.
    pub fn lease(&self, req: &LeaseRequest, wait: Duration) -> Result<Option<Lease>, ClientError> {
        let req = LeaseRequest {
            max_jobs: None,
            ..req.clone()
        };
        self.post(
            &format!("/v1/jobs/lease?wait_ms={}", wait.as_millis()),
            &req,
        )
    }

    /// Asks for up to `max_jobs` jobs in one request, waiting up to `wait` for the
    /// first; empty when none came.
    pub fn lease_batch(
        &self,
        req: &LeaseRequest,
        max_jobs: u32,
        wait: Duration,
    ) -> Result<Vec<Lease>, ClientError> {
        let req = LeaseRequest {
            max_jobs: Some(max_jobs),
            ..req.clone()
        };
        let batch: Option<LeaseBatch> = self.post(
            &format!("/v1/jobs/lease?wait_ms={}", wait.as_millis()),
            &req,
        )?;
        Ok(batch.map_or_else(Vec::new, |b| b.leases))
    }

    /// Extends a lease.
    pub fn heartbeat(&self, job_id: &str, hb: &Heartbeat) -> Result<LeaseRenewal, ClientError> {
        self.post(&format!("/v1/jobs/{job_id}/heartbeat"), hb)?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }

    /// Posts a job's output.
    pub fn complete(&self, r: &JobResult) -> Result<serde_json::Value, ClientError> {
        self.post(&format!("/v1/jobs/{}/complete", r.job_id), r)?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }

    /// Posts several jobs' outputs in one request (`POST /v1/jobs/complete`); the
    /// answer has one item per result, in order, each accepted or refused on its own.
    pub fn complete_batch(&self, results: &[JobResult]) -> Result<CompletionAnswer, ClientError> {
        // `CompletionBatch`'s shape, without cloning the outputs.
        #[derive(Serialize)]
        struct Borrowed<'a> {
            results: &'a [JobResult],
        }
        let answer: CompletionAnswer = self
            .post("/v1/jobs/complete", &Borrowed { results })?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))?;
        if answer.results.len() != results.len() {
            return Err(ClientError::Decode(format!(
                "{} answers for {} results",
                answer.results.len(),
                results.len()
            )));
        }
        Ok(answer)
    }

    /// Reports a job that could not be completed.
    pub fn fail(&self, f: &JobFailure) -> Result<serde_json::Value, ClientError> {
        self.post(&format!("/v1/jobs/{}/fail", f.job_id), f)?
            .ok_or_else(|| ClientError::Decode("empty answer".into()))
    }
}
