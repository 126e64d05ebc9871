//! The worker process's service mode: lease jobs from a coordinator, run them
//! (built-in stages through the recipe, external commands from the worker's own
//! configuration), heartbeat while they run, post the results (together, when
//! several are finished); back off while the coordinator is away; on SIGTERM finish
//! the jobs in hand and stop.

pub mod cache;
pub mod config;
pub mod external;
mod queue;

use rotor_api::client::{Client, ClientError};
use rotor_api::study::AnalysisChoice;
use rotor_api::{
    Heartbeat, JobFailure, JobInput, JobKind, JobResult, Lease, LeaseRequest, MAX_JOBS_PER_LEASE,
    MAX_RESULTS_PER_BATCH, Stage, WorkerId,
};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

pub use cache::StageCache;
pub use config::{ExternalCommand, WorkerConfig};
use queue::Queue;

/// How the service runs.
#[derive(Debug, Clone)]
pub struct ServiceOptions {
    /// Coordinator base URL.
    pub server: String,
    /// Bearer token.
    pub token: String,
    /// Jobs run at once (one thread each).
    pub concurrency: usize,
    /// Leases taken ahead of a free slot (`--prefetch`), so that a slot that
    /// finishes a job starts the next one at once instead of after a completion
    /// and a lease request; they are heartbeated while they wait.
    pub prefetch: usize,
    /// External commands.
    pub config: WorkerConfig,
    /// This worker's id (every lease of the process is held under it).
    pub worker_id: String,
    /// Long-poll wait per lease request.
    pub lease_wait: Duration,
    /// The analysis build it presents to the coordinator (default
    /// [`crate::ANALYSIS_ID`], from `rotor_physics`).
    pub analysis_id: String,
    /// Stop once every slot has been free and the coordinator has had no job for
    /// this long (`--idle-exit-s`), so that a batch allocation is not held idle.
    /// A coordinator that cannot be reached does not count as an empty queue.
    pub idle_exit: Option<Duration>,
    /// The set-ups and baseline loads kept between jobs ([`StageCache`]), shared
    /// by the runner threads.
    pub cache: Arc<StageCache>,
}

/// Runs the service until `stop` is set, then returns once every thread has
/// finished its job in hand.
///
/// One thread leases, for all the free slots in one request (`max_jobs`), into a
/// queue; each of the `concurrency` runner threads takes one lease at a time from
/// it, and hands a finished job's output to the posting thread, which sends every
/// output finished by the time it is free in one request (`POST /v1/jobs/complete`)
/// — never waiting for more. A slot is free again once its result is delivered.
/// There are `concurrency + prefetch` slots: the `prefetch` extra leases wait in
/// the queue (heartbeated by the lease thread), so that a runner that finishes a
/// job starts the next at once, while its result is posted and the next lease is
/// asked for. With `prefetch` 0 no lease waits behind another job.
pub fn run(opts: ServiceOptions, stop: Arc<AtomicBool>) -> anyhow::Result<()> {
    let opts = Arc::new(opts);
    let slots = opts.concurrency.max(1);
    let free = Arc::new(Slots {
        free: Mutex::new(slots + opts.prefetch),
        freed: Condvar::new(),
    });
    let queue = Arc::new(Queue::default());
    let (done_tx, done_rx) = mpsc::channel::<Finished>();
    let poster = {
        let opts = opts.clone();
        let stop = stop.clone();
        let free = free.clone();
        std::thread::Builder::new()
            .name("post".into())
            .spawn(move || poster(&opts, &done_rx, &free, &stop))?
    };
    let runners: Vec<_> = (0..slots)
        .map(|k| {
            let opts = opts.clone();
            let stop = stop.clone();
            let queue = queue.clone();
            let free = free.clone();
            let done = done_tx.clone();
            std::thread::Builder::new()
                .name(format!("job-{k}"))
                .spawn(move || runner(&opts, &queue, &done, &free, &stop))
        })
        .collect::<Result<_, _>>()?;
    // Only the runners may hold senders, so that the poster stops after them.
    drop(done_tx);
    let fatal = {
        let opts = opts.clone();
        let stop = stop.clone();
        let free = free.clone();
        let queue = queue.clone();
        std::thread::Builder::new()
            .name("lease".into())
            .spawn(move || {
                let r = lease_loop(&opts, &queue, &free, &stop);
                queue.close();
                r
            })?
            .join()
    };
    // The lease thread has closed the queue: each runner finishes the leases
    // already taken (the queued ones included), then sees the queue closed.
    queue.close();
    for t in runners {
        let _ = t.join();
    }
    // The runners are gone: the poster delivers what they left, then sees its
    // channel closed.
    let _ = poster.join();
    let c = opts.cache.stats();
    tracing::info!(
        set_up_hits = c.context_hits,
        set_up_misses = c.context_misses,
        baseline_hits = c.baseline_hits,
        baseline_misses = c.baseline_misses,
        "worker stopped"
    );
    match fatal {
        Ok(Err(e)) => Err(anyhow::anyhow!(e)),
        Ok(Ok(())) => Ok(()),
        Err(_) => Err(anyhow::anyhow!("the lease thread panicked")),
    }
}

/// The number of runner threads without a job.
struct Slots {
    free: Mutex<usize>,
    freed: Condvar,
}

impl Slots {
    fn count(&self) -> std::sync::MutexGuard<'_, usize> {
        self.free.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn give_back(&self, n: usize) {
        *self.count() += n;
        self.freed.notify_one();
    }
}

/// A job's output waiting for the posting thread.
struct Finished {
    result: JobResult,
    /// Seconds the job ran.
    seconds: f64,
}

fn worker_id(opts: &ServiceOptions) -> WorkerId {
    WorkerId(opts.worker_id.clone())
}

/// Runs the leases handed over by the lease thread, one at a time, until it stops;
/// outputs go to the poster (which frees their slots), failures are reported here.
fn runner(
    opts: &ServiceOptions,
    queue: &Queue,
    done: &mpsc::Sender<Finished>,
    free: &Slots,
    stop: &AtomicBool,
) {
    let client = Client::new(&opts.server, Some(opts.token.clone()));
    let worker_id = worker_id(opts);
    while let Some(lease) = queue.take() {
        let span = tracing::info_span!("job", job = %lease.job.id, kind = ?lease.job.kind,
            study = %lease.job.study_id, design = lease.job.design_index, attempt = lease.job.attempt);
        let finished = {
            let _g = span.enter();
            run_job(&client, opts, &worker_id, lease, stop)
        };
        let handed = finished.is_some_and(|f| done.send(f).is_ok());
        if !handed {
            free.give_back(1);
        }
    }
}

/// Exponential backoff between 50 ms and 5 s.
struct Backoff(Duration);

impl Backoff {
    fn new() -> Self {
        Self(Duration::from_millis(50))
    }
    fn wait(&mut self, stop: &AtomicBool) {
        let until = Instant::now() + self.0;
        while Instant::now() < until && !stop.load(Ordering::Relaxed) {
            std::thread::sleep(Duration::from_millis(20));
        }
        self.0 = (self.0 * 2).min(Duration::from_secs(5));
    }
    fn reset(&mut self) {
        self.0 = Duration::from_millis(50);
    }
}

/// Leases jobs for the free slots until `stop`; an error when the coordinator
/// refuses the token.
fn lease_loop(
    opts: &ServiceOptions,
    queue: &Queue,
    free: &Slots,
    stop: &AtomicBool,
) -> Result<(), String> {
    let client = Client::new(&opts.server, Some(opts.token.clone()));
    let mut kinds = vec![
        JobKind::Trim,
        JobKind::Stability,
        JobKind::Perturb,
        JobKind::Assemble,
        JobKind::Combine,
        JobKind::Condition,
    ];
    if !opts.config.commands.is_empty() {
        kinds.push(JobKind::External);
    }
    let req = LeaseRequest {
        worker_id: worker_id(opts),
        kinds,
        max_jobs: None,
        analysis: Some(opts.analysis_id.clone()),
        slots: Some(opts.concurrency.max(1) as u32),
    };
    let mut backoff = Backoff::new();
    let capacity = opts.concurrency.max(1) + opts.prefetch;
    let id = worker_id(opts);
    // Since when every slot has been free and the queue empty (None: busy).
    let mut idle_since: Option<Instant> = None;
    while !stop.load(Ordering::Relaxed) {
        let n = loop {
            let n = {
                let n = free.count();
                if *n > 0 || stop.load(Ordering::Relaxed) {
                    break *n;
                }
                *free
                    .freed
                    .wait_timeout(n, Duration::from_millis(50))
                    .unwrap_or_else(|e| e.into_inner())
                    .0
            };
            if n > 0 {
                break n;
            }
            queue.beat_waiting(&client, &id, free);
        };
        if stop.load(Ordering::Relaxed) {
            break;
        }
        queue.beat_waiting(&client, &id, free);
        // While leases wait in the queue, a long poll must not outlast their
        // heartbeat period.
        let wait = match queue.shortest_ttl() {
            Some(ttl) => opts.lease_wait.min(ttl / 4),
            None => opts.lease_wait,
        };
        let max_jobs = (n as u32).min(MAX_JOBS_PER_LEASE);
        match client.lease_batch(&req, max_jobs, wait) {
            Ok(leases) => {
                backoff.reset();
                if leases.is_empty() && n == capacity && queue.is_empty() {
                    let since = *idle_since.get_or_insert_with(Instant::now);
                    if let Some(limit) = opts.idle_exit
                        && since.elapsed() >= limit
                    {
                        tracing::info!(
                            idle_s = since.elapsed().as_secs_f64(),
                            "no job for the idle limit (--idle-exit-s); stopping"
                        );
                        break;
                    }
                } else {
                    idle_since = None;
                }
                // Only this thread takes slots, and runners only give them back: at
                // least `n` are still free.
                *free.count() -= leases.len();
                for lease in leases {
                    queue.push(lease);
                }
            }
            Err(e) if e.status() == Some(401) => {
                // A wrong token does not fix itself: stop the whole worker.
                tracing::error!(error = %e, "the coordinator refuses our token; stopping");
                stop.store(true, Ordering::Relaxed);
                return Err(format!("the coordinator refuses the token: {e}"));
            }
            Err(e) => {
                tracing::warn!(error = %e, "lease request failed; backing off");
                backoff.wait(stop);
            }
        }
    }
    Ok(())
}

/// What running a job produced.
enum Outcome {
    Output(serde_json::Value),
    Failure { reason: String, retryable: bool },
}

/// Runs a job from its `input` (the lease's, moved out of it).
fn execute(opts: &ServiceOptions, input: serde_json::Value) -> Outcome {
    let input: JobInput = match serde_json::from_value(input) {
        Ok(i) => i,
        Err(e) => {
            return Outcome::Failure {
                reason: format!("job input is not a JobInput: {e}"),
                retryable: false,
            };
        }
    };
    match input.stage {
        Stage::External => {
            let AnalysisChoice::External(ext) = &input.study.analysis else {
                return Outcome::Failure {
                    reason: "an external job of a study without an external analysis".into(),
                    retryable: false,
                };
            };
            let Some(cmd) = opts.config.commands.get(&ext.command) else {
                let e = external::ExternalError::NotConfigured(ext.command.clone());
                return Outcome::Failure {
                    reason: e.to_string(),
                    retryable: e.retryable(),
                };
            };
            match external::run(cmd, &input) {
                Ok(ev) => match serde_json::to_value(ev) {
                    Ok(v) => Outcome::Output(v),
                    Err(e) => Outcome::Failure {
                        reason: e.to_string(),
                        retryable: false,
                    },
                },
                Err(e) => Outcome::Failure {
                    reason: e.to_string(),
                    retryable: e.retryable(),
                },
            }
        }
        _ => match rotor_physics::recipe::run_stage_with(&input, opts.cache.as_ref()) {
            Ok(v) => Outcome::Output(v),
            // The recipe's errors are properties of the design or of this build:
            // another attempt would fail the same way.
            Err(e) => Outcome::Failure {
                reason: e.to_string(),
                retryable: false,
            },
        },
    }
}

/// Runs one job with heartbeats; its output, for the poster (`None` when there is
/// nothing to post: the lease was lost, or the failure has been reported).
fn run_job(
    client: &Client,
    opts: &ServiceOptions,
    worker_id: &WorkerId,
    mut lease: Lease,
    stop: &AtomicBool,
) -> Option<Finished> {
    let started = Instant::now();
    let (tx, rx) = mpsc::channel();
    {
        let opts = opts.clone();
        // The input is the job's only large part (a perturbation's carries the trim
        // output, a combine its conditions' evaluations): moved, not copied.
        let input = std::mem::take(&mut lease.job.input);
        std::thread::spawn(move || {
            let _ = tx.send(execute(&opts, input));
        });
    }
    let beat = Duration::from_millis((lease.ttl_ms / 3).max(10));
    let job_id = lease.job.id.0.clone();
    let outcome = loop {
        match rx.recv_timeout(beat) {
            Ok(o) => break o,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                break Outcome::Failure {
                    reason: "the analysis thread panicked".into(),
                    retryable: true,
                };
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                let hb = Heartbeat {
                    lease_id: lease.lease_id.clone(),
                    worker_id: worker_id.clone(),
                };
                match client.heartbeat(&job_id, &hb) {
                    Ok(_) => {}
                    Err(e) if e.is_transport() => {
                        tracing::warn!(error = %e, "heartbeat failed; coordinator away");
                    }
                    Err(e) => {
                        // The lease is gone (expired, cancelled): nobody wants the result.
                        tracing::warn!(error = %e, "lease lost; dropping the job");
                        return None;
                    }
                }
            }
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    let (reason, retryable) = match outcome {
        Outcome::Output(output) => {
            return Some(Finished {
                result: JobResult {
                    lease_id: lease.lease_id,
                    job_id: lease.job.id,
                    worker_id: worker_id.clone(),
                    output,
                    run_us: Some(u64::try_from(started.elapsed().as_micros()).unwrap_or(u64::MAX)),
                },
                seconds,
            });
        }
        Outcome::Failure { reason, retryable } => (reason, retryable),
    };
    report_failure(
        client,
        &JobFailure {
            lease_id: lease.lease_id,
            job_id: lease.job.id,
            worker_id: worker_id.clone(),
            reason,
            retryable,
        },
        seconds,
        stop,
    );
    None
}

/// Calls `post` until it gets an answer, backing off while the coordinator is away
/// (even when asked to stop: a result is worth delivering), for at most 120 s.
fn deliver<T>(
    stop: &AtomicBool,
    mut post: impl FnMut() -> Result<T, ClientError>,
) -> Result<T, ClientError> {
    let mut backoff = Backoff::new();
    let give_up = Instant::now() + Duration::from_secs(120);
    let never = AtomicBool::new(false);
    loop {
        match post() {
            // The coordinator unreachable, overloaded (503) or out of disk (507):
            // nothing was stored, the same post later is answered as the first.
            Err(e)
                if (e.is_transport() || matches!(e.status(), Some(503 | 507)))
                    && Instant::now() < give_up =>
            {
                tracing::warn!(error = %e, "cannot post the result; retrying");
                backoff.wait(if stop.load(Ordering::Relaxed) {
                    &never
                } else {
                    stop
                });
            }
            r => return r,
        }
    }
}

fn report_failure(client: &Client, f: &JobFailure, seconds: f64, stop: &AtomicBool) {
    match deliver(stop, || client.fail(f)) {
        Ok(answer) => {
            tracing::warn!(job = %f.job_id, seconds, reason = f.reason, ?answer, "job failed")
        }
        Err(e) => log_refusal(&e),
    }
}

/// Posts the runners' outputs until they have all stopped: each time it is free,
/// everything finished so far in one request (up to [`MAX_RESULTS_PER_BATCH`]).
fn poster(opts: &ServiceOptions, rx: &mpsc::Receiver<Finished>, free: &Slots, stop: &AtomicBool) {
    let client = Client::new(&opts.server, Some(opts.token.clone()));
    while let Ok(first) = rx.recv() {
        let mut batch = vec![first];
        while batch.len() < MAX_RESULTS_PER_BATCH {
            match rx.try_recv() {
                Ok(f) => batch.push(f),
                Err(_) => break,
            }
        }
        post_batch(&client, &batch, stop);
        free.give_back(batch.len());
    }
}

/// Delivers `batch`: alone through `/v1/jobs/{id}/complete`, several through
/// `/v1/jobs/complete`; a batch too large for the coordinator is sent one by one.
fn post_batch(client: &Client, batch: &[Finished], stop: &AtomicBool) {
    if let [one] = batch {
        return post_one(client, one, stop);
    }
    let results: Vec<JobResult> = batch.iter().map(|f| f.result.clone()).collect();
    match deliver(stop, || client.complete_batch(&results)) {
        Ok(answer) => {
            for (f, item) in batch.iter().zip(answer.results) {
                if item.status.is_stored() {
                    tracing::info!(job = %item.job_id, seconds = f.seconds, status = ?item.status,
                        "job completed");
                } else {
                    tracing::warn!(job = %item.job_id, status = ?item.status, message = item.message,
                        "result refused; dropping the job");
                }
            }
        }
        Err(e) if e.status() == Some(413) => {
            for f in batch {
                post_one(client, f, stop);
            }
        }
        Err(e) => log_refusal(&e),
    }
}

fn post_one(client: &Client, f: &Finished, stop: &AtomicBool) {
    match deliver(stop, || client.complete(&f.result)) {
        Ok(answer) => tracing::info!(job = %f.result.job_id, seconds = f.seconds, ?answer,
            "job completed"),
        Err(e) if e.status() == Some(413) => {
            // Too large for the coordinator: say so instead of letting the lease
            // expire and the job run again to the same end.
            tracing::warn!(error = %e, "result too large; reporting a failure");
            let r = &f.result;
            report_failure(
                client,
                &JobFailure {
                    lease_id: r.lease_id.clone(),
                    job_id: r.job_id.clone(),
                    worker_id: r.worker_id.clone(),
                    reason:
                        "the job's output is larger than the coordinator accepts (max_result_bytes)"
                            .into(),
                    retryable: false,
                },
                f.seconds,
                stop,
            );
        }
        Err(e) => log_refusal(&e),
    }
}

fn log_refusal(e: &ClientError) {
    tracing::warn!(error = %e, code = e.code().unwrap_or(""), "result refused; dropping the job");
}
