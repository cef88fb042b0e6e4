//! What bounds every request: sizes, times, and the compute slots that run
//! the library's work, shared fairly between clients.
//!
//! The library's work runs on blocking threads, at most [`Compute::slots`]
//! at once (one per core). A client (an IP address) holds at most
//! `per_client` of them, so one client sending expensive input can take a
//! share of the machine, never all of it; a request that waits longer than
//! [`QUEUE_WAIT`] for a slot, or finds [`MAX_WAITING`] requests already
//! waiting, is answered 503 at once. A computation that outlives
//! [`REQUEST_TIMEOUT`] is answered 503 too, but it cannot be stopped midway
//! (the library has no cancellation): it keeps its slot until it ends, and
//! while it runs its client's new requests are refused at once, so the cost
//! of a slow input falls on its sender. The library's shape limits and work
//! budgets (`crate::symbolic::budget`) bound every computation, so this is a
//! guard for a machine under load more than for hostile input.
//!
//! Grading a class is the one computation that can be stopped: it checks its
//! answers in chunks and each answer within a work budget, so it is given
//! longer (`serve --grade-seconds`, default [`GRADE_TIMEOUT`]) and, past it,
//! told to stop ([`run_within`]), as it is when its client goes away; it then
//! ends within one answer's budget and frees its slot. At most [`MAX_UPLOADS`] uploads are held in memory at once.

use std::collections::{HashMap, VecDeque};
use std::net::IpAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tokio::sync::oneshot;

/// The largest request body: a class's submissions file and exercise
/// files, sent as JSON to `/api/grade`.
pub const MAX_UPLOAD: usize = 4 << 20;
/// The longest query string accepted (an expression is at most 10,000
/// bytes, percent-encoding may triple it).
pub const MAX_QUERY: usize = 48 << 10;
/// Time allowed for a client to send a request's headers.
pub const HEADER_TIMEOUT: Duration = Duration::from_secs(10);
/// Time allowed for a request body to arrive.
pub const BODY_TIMEOUT: Duration = Duration::from_secs(20);
/// Time allowed for a computation, from the moment it has a slot.
pub const REQUEST_TIMEOUT: Duration = Duration::from_secs(10);
/// Time allowed, by default, for grading one class upload, from the moment
/// it has a slot (`serve --grade-seconds` sets another). A 3 MB class of
/// distinct answers takes `oscillate grade` under a second on two cores
/// (about twice that on the one thread of a client's share), but answers
/// that each use much of their work budget (up to 0.1 s apiece) can take
/// minutes, and [`REQUEST_TIMEOUT`] would cut a class short with a 503.
pub const GRADE_TIMEOUT: Duration = Duration::from_secs(60);
/// Class uploads held in memory at once, being read, waiting for a slot or
/// being graded: each holds its body, its parsed text and its report (tens
/// of MB for the largest), so memory stays bounded however many clients
/// upload; beyond, a 503 at once.
pub const MAX_UPLOADS: usize = 8;
/// The longest a request waits for a compute slot before a 503.
pub const QUEUE_WAIT: Duration = Duration::from_secs(2);
/// Requests allowed to wait for a slot; beyond, 503 at once.
pub const MAX_WAITING: usize = 256;
/// Open connections; beyond, a new connection gets a 503 and is closed.
pub const MAX_CONNECTIONS: usize = 1024;

/// Why a computation was not run, or not finished.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Busy {
    /// Too many requests are already waiting.
    Full,
    /// No slot became free within [`QUEUE_WAIT`].
    Waited,
    /// This client's earlier request is still being computed.
    Runaway,
    /// The computation took longer than [`REQUEST_TIMEOUT`].
    TooLong,
    /// The computation panicked: a bug (the library does not panic on any
    /// input by design), logged on standard error and answered 500 without
    /// its message, which is for the log, not the client.
    Panicked,
}

impl Busy {
    /// The message of the 503 response.
    pub fn message(self) -> &'static str {
        match self {
            Busy::Full | Busy::Waited => "the server is busy; try again in a moment",
            Busy::Runaway => {
                "your previous request is still being computed; try again when it has finished"
            }
            Busy::TooLong => "this input takes too long to compute; try a simpler one",
            Busy::Panicked => "an internal error occurred while computing this; please report it",
        }
    }
}

/// What a finished blocking job's failure to give a value means: a panic
/// is [`Busy::Panicked`], its message written on standard error (the
/// client is told only that there was an internal error); a job cancelled
/// (the runtime shutting down) was not finished, and the server is too
/// busy to finish it: [`Busy::Waited`], try again.
pub fn failed(error: tokio::task::JoinError) -> Busy {
    if !error.is_panic() {
        return Busy::Waited;
    }
    let payload = error.into_panic();
    let message = payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)");
    eprintln!("oscillate serve: internal error: a computation panicked: {message}");
    Busy::Panicked
}

struct Job {
    client: IpAddr,
    runaway: bool,
}

#[derive(Default)]
struct State {
    next_id: u64,
    jobs: HashMap<u64, Job>,
    waiting: VecDeque<(IpAddr, oneshot::Sender<u64>)>,
}

impl State {
    fn running(&self, client: IpAddr) -> usize {
        self.jobs.values().filter(|j| j.client == client).count()
    }

    fn start(&mut self, client: IpAddr) -> u64 {
        self.next_id += 1;
        self.jobs.insert(
            self.next_id,
            Job {
                client,
                runaway: false,
            },
        );
        self.next_id
    }
}

/// The compute slots and who holds them.
pub struct Compute {
    /// How many computations run at once.
    pub slots: usize,
    /// How many of them one client may hold.
    pub per_client: usize,
    state: Mutex<State>,
}

/// A held slot; dropping it frees the slot for the next waiting client
/// that is under its share.
pub struct Permit {
    compute: Arc<Compute>,
    id: u64,
}

impl Compute {
    /// `slots` slots (at least 1), each client holding at most half of them
    /// (at least 1).
    pub fn new(slots: usize) -> Arc<Compute> {
        let slots = slots.max(1);
        Arc::new(Compute {
            slots,
            per_client: (slots / 2).max(1),
            state: Mutex::new(State::default()),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        // A panic while holding the lock leaves counts that are still
        // consistent (every update is a single insert or remove).
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Waits for a slot for `client`, or says why not.
    pub async fn acquire(self: &Arc<Self>, client: IpAddr) -> Result<Permit, Busy> {
        let receiver = {
            let mut state = self.lock();
            if state.jobs.values().any(|j| j.client == client && j.runaway) {
                return Err(Busy::Runaway);
            }
            if state.jobs.len() < self.slots && state.running(client) < self.per_client {
                let id = state.start(client);
                return Ok(Permit {
                    compute: Arc::clone(self),
                    id,
                });
            }
            if state.waiting.len() >= MAX_WAITING {
                return Err(Busy::Full);
            }
            let (sender, receiver) = oneshot::channel();
            state.waiting.push_back((client, sender));
            receiver
        };
        let mut receiver = receiver;
        match tokio::time::timeout(QUEUE_WAIT, &mut receiver).await {
            Ok(Ok(id)) => Ok(Permit {
                compute: Arc::clone(self),
                id,
            }),
            Ok(Err(_)) => Err(Busy::Waited),
            Err(_) => {
                // A slot may have been granted just as the wait ended: take
                // it rather than leak it.
                receiver.close();
                match receiver.try_recv() {
                    Ok(id) => Ok(Permit {
                        compute: Arc::clone(self),
                        id,
                    }),
                    Err(_) => Err(Busy::Waited),
                }
            }
        }
    }

    /// Marks a held slot's computation as having outlived its request.
    fn mark_runaway(&self, id: u64) {
        if let Some(job) = self.lock().jobs.get_mut(&id) {
            job.runaway = true;
        }
    }

    fn release(&self, id: u64) {
        let mut state = self.lock();
        state.jobs.remove(&id);
        // Give free slots to the first waiters under their share; waiters
        // that gave up (closed receivers) are skipped.
        let mut index = 0;
        while state.jobs.len() < self.slots && index < state.waiting.len() {
            let client = state.waiting[index].0;
            if state.running(client) >= self.per_client {
                index += 1;
                continue;
            }
            let Some((client, sender)) = state.waiting.remove(index) else {
                break;
            };
            let id = state.start(client);
            if sender.send(id).is_err() {
                state.jobs.remove(&id);
            }
        }
    }

    /// How many computations are running now.
    #[cfg(test)]
    pub fn running(&self) -> usize {
        self.lock().jobs.len()
    }
}

impl Drop for Permit {
    fn drop(&mut self) {
        self.compute.release(self.id);
    }
}

/// Runs `job` on a blocking thread under a slot for `client`, within
/// [`REQUEST_TIMEOUT`].
pub async fn run<T: Send + 'static>(
    compute: &Arc<Compute>,
    client: IpAddr,
    job: impl FnOnce() -> T + Send + 'static,
) -> Result<T, Busy> {
    run_within(compute, client, REQUEST_TIMEOUT, None, job).await
}

/// [`run`] within `timeout`. With `stop`, a job that can be stopped (it
/// watches the flag): past the timeout, or when the request is dropped (its
/// client went away), the flag is set, and the job, which ends soon after, is
/// not counted a runaway, so its client's next request waits for the slot
/// rather than being refused.
pub async fn run_within<T: Send + 'static>(
    compute: &Arc<Compute>,
    client: IpAddr,
    timeout: Duration,
    stop: Option<Arc<AtomicBool>>,
    job: impl FnOnce() -> T + Send + 'static,
) -> Result<T, Busy> {
    // Set when this future ends, however it ends: past the timeout, and
    // also when the client goes away and the request is dropped, so that an
    // abandoned upload stops grading (after a finished job it changes
    // nothing).
    let _stop_on_exit = StopOnDrop(stop.clone());
    let permit = compute.acquire(client).await?;
    let id = permit.id;
    let handle = tokio::task::spawn_blocking(move || {
        // The slot is held until the work itself ends, even when the
        // request has been answered already.
        let _permit = permit;
        job()
    });
    match tokio::time::timeout(timeout, handle).await {
        Ok(Ok(value)) => Ok(value),
        // The job panicked: a bug, reported as a failure of this request
        // only (the library never panics on input by design). Its slot was
        // freed as the panic unwound the job.
        Ok(Err(e)) => Err(failed(e)),
        Err(_) => {
            if stop.is_none() {
                compute.mark_runaway(id);
            }
            Err(Busy::TooLong)
        }
    }
}

/// Sets its flag when dropped.
struct StopOnDrop(Option<Arc<AtomicBool>>);

impl Drop for StopOnDrop {
    fn drop(&mut self) {
        if let Some(stop) = &self.0 {
            stop.store(true, Ordering::Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ip(last: u8) -> IpAddr {
        IpAddr::from([127, 0, 0, last])
    }

    #[tokio::test(flavor = "current_thread")]
    async fn one_client_holds_at_most_its_share() {
        let compute = Compute::new(2);
        assert_eq!(compute.per_client, 1);
        let first = compute.acquire(ip(1)).await.expect("a free slot");
        // The second slot is free, but not for the same client: it waits
        // and gives up.
        tokio::time::pause();
        let again = compute.acquire(ip(1)).await;
        assert_eq!(again.err(), Some(Busy::Waited));
        // Another client gets it at once.
        let other = compute.acquire(ip(2)).await.expect("another client's slot");
        assert_eq!(compute.running(), 2);
        drop(first);
        drop(other);
        assert_eq!(compute.running(), 0);
    }

    #[tokio::test(flavor = "current_thread")]
    async fn a_freed_slot_goes_to_the_next_waiter_under_its_share() {
        let compute = Compute::new(2);
        let a = compute.acquire(ip(1)).await.expect("slot");
        let b = compute.acquire(ip(2)).await.expect("slot");
        let waiting_a = {
            let c = Arc::clone(&compute);
            tokio::spawn(async move { c.acquire(ip(1)).await.map(|_| ()) })
        };
        let waiting_c = {
            let c = Arc::clone(&compute);
            tokio::spawn(async move { c.acquire(ip(3)).await.map(|p| p.id) })
        };
        tokio::task::yield_now().await;
        // Client 2's slot frees: client 1 (first in line) is at its share,
        // so client 3 gets it.
        drop(b);
        let granted = waiting_c.await.expect("task");
        assert!(granted.is_ok());
        drop(a);
        assert!(waiting_a.await.expect("task").is_ok());
    }

    #[tokio::test(flavor = "current_thread")]
    async fn a_panicking_job_is_an_internal_error_and_frees_its_slot() {
        let compute = Compute::new(2);
        // No input makes the library panic, so the job panics itself: what
        // is tested is how a panic, whatever its cause, is reported.
        let plain = run(&compute, ip(1), || -> u32 { panic!("a bug") }).await;
        assert_eq!(plain.err(), Some(Busy::Panicked));
        assert_eq!(compute.running(), 0);
        // A job that can be stopped (grading) is reported the same way, not
        // as one that took too long.
        let stop = Arc::new(AtomicBool::new(false));
        let graded = run_within(
            &compute,
            ip(1),
            Duration::from_secs(60),
            Some(stop),
            || -> u32 { panic!("{}", String::from("a bug with a formatted message")) },
        )
        .await;
        assert_eq!(graded.err(), Some(Busy::Panicked));
        assert_eq!(compute.running(), 0);
        // The client is not refused afterwards: a panic is no runaway.
        assert_eq!(run(&compute, ip(1), || 7).await, Ok(7));
        let message = Busy::Panicked.message();
        assert!(
            message.starts_with("an internal error occurred"),
            "{message}"
        );
        assert!(!message.contains("a bug"));
    }

    #[tokio::test(flavor = "current_thread")]
    async fn a_cancelled_job_is_not_called_a_panic() {
        let handle = tokio::spawn(std::future::pending::<()>());
        handle.abort();
        let error = handle.await.expect_err("aborted");
        assert_eq!(failed(error), Busy::Waited);
    }

    #[tokio::test(flavor = "current_thread")]
    async fn a_runaway_computation_refuses_its_client_only() {
        let compute = Compute::new(2);
        let permit = compute.acquire(ip(1)).await.expect("slot");
        compute.mark_runaway(permit.id);
        assert_eq!(compute.acquire(ip(1)).await.err(), Some(Busy::Runaway));
        assert!(compute.acquire(ip(2)).await.is_ok());
        drop(permit);
        assert!(compute.acquire(ip(1)).await.is_ok());
    }
}
