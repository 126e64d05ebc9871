//! The leases a worker holds before their jobs start: taken ahead of a free slot
//! (`--prefetch`), kept alive by the lease thread's heartbeats until a runner
//! takes them.

use super::Slots;
use rotor_api::client::Client;
use rotor_api::{Heartbeat, JobId, Lease, LeaseId, WorkerId};
use std::collections::VecDeque;
use std::sync::{Condvar, Mutex};
use std::time::{Duration, Instant};

/// Leases taken and not yet started, oldest first: the runners take from the
/// front; the lease thread adds to the back and heartbeats what waits
/// ([`Queue::beat_waiting`]), so that a lease taken ahead of a free slot
/// (`--prefetch`) does not expire before its job starts.
#[derive(Default)]
pub(super) struct Queue {
    state: Mutex<QueueState>,
    ready: Condvar,
}

#[derive(Default)]
struct QueueState {
    waiting: VecDeque<Waiting>,
    closed: bool,
}

struct Waiting {
    lease: Lease,
    /// When the lease was granted or last heartbeated.
    beaten: Instant,
}

impl Queue {
    fn state(&self) -> std::sync::MutexGuard<'_, QueueState> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub(super) fn push(&self, lease: Lease) {
        self.state().waiting.push_back(Waiting {
            lease,
            beaten: Instant::now(),
        });
        self.ready.notify_one();
    }

    /// No more leases will come; the runners empty the queue, then stop.
    pub(super) fn close(&self) {
        self.state().closed = true;
        self.ready.notify_all();
    }

    /// The next lease to run; `None` once the queue is closed and empty.
    pub(super) fn take(&self) -> Option<Lease> {
        let mut st = self.state();
        loop {
            if let Some(w) = st.waiting.pop_front() {
                return Some(w.lease);
            }
            if st.closed {
                return None;
            }
            st = self.ready.wait(st).unwrap_or_else(|e| e.into_inner());
        }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.state().waiting.is_empty()
    }

    /// The shortest lease duration among the waiting leases.
    pub(super) fn shortest_ttl(&self) -> Option<Duration> {
        let st = self.state();
        st.waiting
            .iter()
            .map(|w| Duration::from_millis(w.lease.ttl_ms))
            .min()
    }

    /// Heartbeats every waiting lease a third of its duration old; drops (and
    /// gives the slot back for) one the coordinator says is gone. The requests go
    /// out without the lock held, so the runners can take leases meanwhile.
    pub(super) fn beat_waiting(&self, client: &Client, worker_id: &WorkerId, free: &Slots) {
        let due: Vec<(LeaseId, JobId)> = {
            let st = self.state();
            st.waiting
                .iter()
                .filter(|w| w.beaten.elapsed() >= Duration::from_millis(w.lease.ttl_ms / 3))
                .map(|w| (w.lease.lease_id.clone(), w.lease.job.id.clone()))
                .collect()
        };
        for (lease_id, job_id) in due {
            let hb = Heartbeat {
                lease_id: lease_id.clone(),
                worker_id: worker_id.clone(),
            };
            let lost = match client.heartbeat(&job_id.0, &hb) {
                Ok(_) => false,
                Err(e) if e.is_transport() => {
                    tracing::warn!(error = %e, job = %job_id, "heartbeat failed; coordinator away");
                    false
                }
                Err(e) => {
                    tracing::warn!(error = %e, job = %job_id, "lease lost before the job started; dropping it");
                    true
                }
            };
            let mut st = self.state();
            let Some(k) = st.waiting.iter().position(|w| w.lease.lease_id == lease_id) else {
                // A runner took it meanwhile: its own heartbeats keep it.
                continue;
            };
            if lost {
                st.waiting.remove(k);
                drop(st);
                free.give_back(1);
            } else {
                st.waiting[k].beaten = Instant::now();
            }
        }
    }
}
