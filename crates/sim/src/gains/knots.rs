//! `F`, `G` of eq. (12)-(13) at the nominal's knots, from the dual-number linearization of the
//! inverse dynamics at the tabulated `(q0, qd0, qdd0)`
//! ([`Workspace::state_space_at_acceleration`]: at a knot `qdd0` is known, so no forward
//! dynamics is needed to recover it).
//!
//! The knots are independent, so they can be split over threads (`std::thread::scope`, one
//! workspace per thread); the result does not depend on the thread count. Two ways:
//! [`knot_stages`] computes them all before the sweep, and [`KnotQueue`] hands them to the
//! sweep as it reads them, from tf down, with helper threads working ahead of it in the same
//! order (the sweep's thread computes a knot itself when no helper has claimed it yet, so it
//! never waits on a helper that has not started, and also one a helper has claimed but not
//! finished within 50 µs, so a helper that lost its CPU on a busy machine delays it by no more).
//! A reader with nothing to do (the discrete sweep's recursion waiting for a period) computes
//! knots from the bottom ([`KnotSource::work_ahead`]), which no one needs soon. The queue's
//! knots live in one buffer ([`KnotSlab`]), each written in place by the thread that computes
//! it: no allocation per knot, and one free at the end instead of two per knot (dropping
//! 4,002 matrices allocated on the helpers' threads took about 0.8 ms for the PUMA-560).

use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, OnceLock, PoisonError};
use std::time::{Duration, Instant};

use dynamics::{DynamicsError, Model, Workspace};
use sweep::{BoxError, KnotSource, MatrixRef, Stage, StageRef};

use crate::error::{Evaluation, Result, SimError};
use crate::nominal::Nominal;

/// `F`, `G` at knot `k`, written column-major into `f`, `g`.
fn linearize_knot(
    model: &Model,
    nominal: &Nominal,
    ws: &mut Workspace,
    k: usize,
    f: &mut [f64],
    g: &mut [f64],
) -> std::result::Result<(), DynamicsError> {
    ws.state_space_at_acceleration_into(
        model,
        nominal.row(&nominal.q, k),
        nominal.row(&nominal.qd, k),
        nominal.row(&nominal.qdd, k),
        f,
        g,
    )
}

/// The error of knot `k`'s linearization.
fn knot_error(nominal: &Nominal, k: usize, source: DynamicsError) -> SimError {
    SimError::DynamicsAt {
        evaluation: Evaluation::StateSpace,
        t: k as f64 * nominal.h,
        source,
    }
}

/// Stages with `F`, `G` at every knot of `nominal` (`H` blocks zero), on `threads` threads
/// (at least 1; contiguous chunks of knots, each thread with its own workspace).
pub(super) fn knot_stages(model: &Model, nominal: &Nominal, threads: usize) -> Result<Vec<Stage>> {
    let n = nominal.n;
    let nk = nominal.intervals + 1;
    let mut stages: Vec<Stage> = (0..nk).map(|_| Stage::zeros(2 * n, n)).collect();
    let run = |first: usize, chunk: &mut [Stage]| -> Result<()> {
        let mut ws = Workspace::new(model);
        for (i, st) in chunk.iter_mut().enumerate() {
            let (f, g) = (st.f.as_mut_slice(), st.g.as_mut_slice());
            linearize_knot(model, nominal, &mut ws, first + i, f, g)
                .map_err(|e| knot_error(nominal, first + i, e))?;
        }
        Ok(())
    };
    let threads = threads.clamp(1, nk);
    if threads == 1 {
        run(0, &mut stages)?;
        return Ok(stages);
    }
    let per = nk.div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = stages
            .chunks_mut(per)
            .enumerate()
            .map(|(c, chunk)| {
                let run = &run;
                s.spawn(move || run(c * per, chunk))
            })
            .collect();
        handles.into_iter().try_for_each(|h| {
            h.join().map_err(|_| SimError::Panicked {
                what: "a knot linearization thread",
            })?
        })
    })?;
    Ok(stages)
}

/// Every knot's `F` then `G` (column-major, `nx² + nx·n` values a knot) in one buffer: one
/// allocation for all knots, each written in place by the thread that computes it.
pub(super) struct KnotSlab {
    values: Vec<f64>,
    per_knot: usize,
}

impl KnotSlab {
    pub(super) fn new(nominal: &Nominal) -> Self {
        let (n, nx) = (nominal.n, 2 * nominal.n);
        let per_knot = nx * nx + nx * n;
        Self {
            values: vec![0.0; (nominal.intervals + 1) * per_knot],
            per_knot,
        }
    }
}

/// [`linearize_knot`] into one knot's buffer, `F` then `G`.
fn linearize_knot_into(
    model: &Model,
    nominal: &Nominal,
    ws: &mut Workspace,
    k: usize,
    out: &mut [f64],
) -> std::result::Result<(), DynamicsError> {
    let nx = 2 * nominal.n;
    let (f, g) = out.split_at_mut(nx * nx);
    linearize_knot(model, nominal, ws, k, f, g)
}

/// A computed knot's `F`, `G`: its place in the slab, or (when that place was taken by a
/// thread that has not delivered) a buffer of its own.
enum KnotValues<'a> {
    Slab(&'a [f64]),
    Own(Box<[f64]>),
}

impl KnotValues<'_> {
    fn as_slice(&self) -> &[f64] {
        match self {
            KnotValues::Slab(v) => v,
            KnotValues::Own(v) => v,
        }
    }
}

/// What a knot's slot holds once set: its values, or why it has none.
type KnotSlot<'a> = OnceLock<std::result::Result<KnotValues<'a>, KnotFailure>>;

/// Why a knot has no values: its dynamics error, or a panic of the thread computing it.
#[derive(Debug, Clone)]
enum KnotFailure {
    Dynamics(DynamicsError),
    Panicked,
}

/// The knot linearizations shared by the sweep's thread and helper threads; each knot is computed
/// once, by whichever thread claims it (claims go from the last knot down, the order in which
/// the backward sweep reads them), into its place in a [`KnotSlab`].
pub(super) struct KnotQueue<'a> {
    model: &'a Model,
    nominal: &'a Nominal,
    /// Each knot's `F`, `G` once computed (the `H` blocks are not stored: the table holds them
    /// constant), or why it has none.
    slots: Vec<KnotSlot<'a>>,
    /// Each knot's place in the slab, until the first thread to compute the knot takes it.
    places: Vec<Mutex<Option<&'a mut [f64]>>>,
    /// Values a knot (`F`, `G`).
    per_knot: usize,
    /// Knots not claimed yet: `bottom .. unclaimed`; the next claim is `unclaimed - 1`, the next
    /// claim from below ([`KnotQueue::claim_bottom`]) `bottom`. The two ends are separate
    /// atomics: where they meet, a knot may be claimed from both, and computed twice (the same
    /// bits; the first to finish sets it).
    unclaimed: AtomicUsize,
    bottom: AtomicUsize,
    /// Set when the sweep is over: helpers stop claiming.
    done: AtomicBool,
}

impl<'a> KnotQueue<'a> {
    pub(super) fn new(model: &'a Model, nominal: &'a Nominal, slab: &'a mut KnotSlab) -> Self {
        let nk = nominal.intervals + 1;
        Self {
            model,
            nominal,
            slots: (0..nk).map(|_| OnceLock::new()).collect(),
            places: slab
                .values
                .chunks_exact_mut(slab.per_knot)
                .map(|place| Mutex::new(Some(place)))
                .collect(),
            per_knot: slab.per_knot,
            unclaimed: AtomicUsize::new(nk),
            bottom: AtomicUsize::new(0),
            done: AtomicBool::new(false),
        }
    }

    /// The next knot to compute from the top (the order the sweep reads them), if any is left.
    fn claim(&self) -> Option<usize> {
        let bottom = self.bottom.load(Ordering::Acquire);
        self.unclaimed
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |u| {
                u.checked_sub(1).filter(|&k| k >= bottom)
            })
            .ok()
            .map(|u| u - 1)
    }

    /// The lowest knot not claimed yet, if any is left: work for a thread that would otherwise
    /// wait, on knots the sweep reads last (so no reader waits for it soon).
    fn claim_bottom(&self) -> Option<usize> {
        let top = self.unclaimed.load(Ordering::Acquire);
        self.bottom
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |b| {
                (b < top).then_some(b + 1)
            })
            .ok()
    }

    /// Knot `k` is not claimed yet.
    fn unclaimed(&self, k: usize) -> bool {
        self.bottom.load(Ordering::Acquire) <= k && k < self.unclaimed.load(Ordering::Acquire)
    }

    /// Computes claimed knot `k` into its place and sets its slot.
    fn compute(&self, k: usize, ws: &mut Workspace) {
        // Should the linearization panic, the slot still gets an error (set on unwinding), so
        // the sweep's thread does not wait for it forever.
        let _filled = FillOnUnwind(&self.slots[k]);
        // The claimant, or the sweep's thread when it stopped waiting for the claimant: both
        // compute the same bits. The first to start takes the knot's place in the slab, the
        // second computes into a buffer of its own; whichever finishes first sets the slot.
        let place = self.places[k]
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        let r = match place {
            Some(place) => linearize_knot_into(self.model, self.nominal, ws, k, place)
                .map(|()| KnotValues::Slab(place)),
            None => {
                let mut own = vec![0.0; self.per_knot].into_boxed_slice();
                linearize_knot_into(self.model, self.nominal, ws, k, &mut own)
                    .map(|()| KnotValues::Own(own))
            }
        };
        let _ = self.slots[k].set(r.map_err(KnotFailure::Dynamics));
    }

    /// Knot `k`'s `F`, `G` as a stage (its `H` blocks empty: the table holds them constant).
    fn stage<'v>(&self, values: &'v [f64]) -> StageRef<'v> {
        let nx = 2 * self.nominal.n;
        let (f, g) = values.split_at(nx * nx);
        StageRef([
            MatrixRef {
                shape: (nx, nx),
                data: f,
            },
            MatrixRef {
                shape: (nx, self.nominal.n),
                data: g,
            },
            MatrixRef::EMPTY,
            MatrixRef::EMPTY,
            MatrixRef::EMPTY,
        ])
    }

    /// A helper thread's loop: claims and computes knots until none is left or the sweep is over.
    pub(super) fn help(&self) {
        let mut ws = Workspace::new(self.model);
        while !self.done.load(Ordering::Acquire) {
            match self.claim() {
                Some(k) => self.compute(k, &mut ws),
                None => break,
            }
        }
    }

    /// Tells the helpers the sweep is over.
    pub(super) fn finish(&self) {
        self.done.store(true, Ordering::Release);
    }

    /// The sweep's side of the queue (a [`KnotSource`] on the calling thread).
    pub(super) fn reader(&self) -> KnotReader<'_, 'a> {
        KnotReader {
            queue: self,
            ws: RefCell::new(Workspace::new(self.model)),
            failed: Cell::new(None),
        }
    }

    /// The error of knot `k` as the batch computation reports it, if it failed.
    pub(super) fn error(&self, k: usize) -> Option<SimError> {
        match self.slots[k].get() {
            Some(Err(failure)) => Some(self.failure_error(k, failure)),
            _ => None,
        }
    }

    /// Knot `k`'s failure as the batch computation reports it.
    fn failure_error(&self, k: usize, failure: &KnotFailure) -> SimError {
        match failure {
            KnotFailure::Dynamics(e) => knot_error(self.nominal, k, e.clone()),
            KnotFailure::Panicked => SimError::Panicked {
                what: "a knot linearization",
            },
        }
    }
}

/// Sets its slot to an error when dropped empty (a panic between claim and store).
struct FillOnUnwind<'s, 'a>(&'s KnotSlot<'a>);

impl Drop for FillOnUnwind<'_, '_> {
    fn drop(&mut self) {
        let _ = self.0.set(Err(KnotFailure::Panicked));
    }
}

/// The sweep thread's reader of a [`KnotQueue`]: a knot not yet claimed by a helper is computed
/// here (with this reader's workspace); one a helper is computing is waited for.
pub(super) struct KnotReader<'q, 'a> {
    queue: &'q KnotQueue<'a>,
    ws: RefCell<Workspace>,
    /// The knot whose error the sweep was given.
    failed: Cell<Option<usize>>,
}

impl KnotReader<'_, '_> {
    /// The knot whose error ended the sweep, if one did.
    pub(super) fn failed_knot(&self) -> Option<usize> {
        self.failed.get()
    }
}

impl KnotSource for KnotReader<'_, '_> {
    fn knot_count(&self) -> usize {
        self.queue.slots.len()
    }

    fn knot(&self, k: usize) -> std::result::Result<StageRef<'_>, BoxError> {
        let q = self.queue;
        let mut waiting_since: Option<Instant> = None;
        loop {
            if let Some(r) = q.slots[k].get() {
                return match r {
                    Ok(values) => Ok(q.stage(values.as_slice())),
                    Err(failure) => {
                        self.failed.set(Some(k));
                        Err(Box::new(q.failure_error(k, failure)))
                    }
                };
            }
            if q.unclaimed(k) {
                // Not claimed yet: compute the next claims here until `k` is taken.
                if let Some(j) = q.claim() {
                    q.compute(j, &mut self.ws.borrow_mut());
                }
                continue;
            }
            // A helper is computing `k` (about 7 µs for the PUMA-560). On a busy machine it may
            // have lost its CPU: after a few knots' time, compute `k` here as well (the same
            // bits; whichever finishes first fills the slot).
            let since = *waiting_since.get_or_insert_with(Instant::now);
            if since.elapsed() > STOP_WAITING {
                q.compute(k, &mut self.ws.borrow_mut());
            } else {
                std::hint::spin_loop();
            }
        }
    }

    fn work_ahead(&self) -> bool {
        let q = self.queue;
        match q.claim_bottom() {
            Some(k) => {
                if q.slots[k].get().is_none() {
                    q.compute(k, &mut self.ws.borrow_mut());
                }
                true
            }
            None => false,
        }
    }
}

/// How long the sweep's thread waits for a knot a helper has claimed before computing it too.
const STOP_WAITING: Duration = Duration::from_micros(50);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gains::tests::builtin_at_100_hz;

    /// The sweep's thread gets every knot: one no helper has claimed (computed on demand, in its
    /// place in the slab), and one a helper claimed but never stores (computed after the wait,
    /// into a buffer of its own: the helper holds the knot's place); both equal the batch
    /// linearization bit for bit.
    #[test]
    fn the_reader_computes_unclaimed_knots_and_those_of_a_stalled_helper() {
        let (_, robot, nominal) = builtin_at_100_hz();
        let batch = knot_stages(&robot.control, &nominal, 1).unwrap();
        let mut slab = KnotSlab::new(&nominal);
        let queue = KnotQueue::new(&robot.control, &nominal, &mut slab);
        let same = |st: StageRef<'_>, b: &Stage| {
            st.0[0].data == b.f.as_slice() && st.0[1].data == b.g.as_slice()
        };
        // A "helper" claims the last knot, takes its place in the slab and stalls.
        let last = queue.claim().unwrap();
        assert_eq!(last, nominal.intervals);
        let taken = queue.places[last].lock().unwrap().take();
        assert!(taken.is_some());
        let reader = queue.reader();
        let start = Instant::now();
        let st = reader.knot(last).unwrap();
        assert!(start.elapsed() >= STOP_WAITING);
        assert!(same(st, &batch[last]));
        // Knots below are unclaimed: the reader claims down to the one it needs.
        let k = last - 3;
        let st = reader.knot(k).unwrap();
        assert!(same(st, &batch[k]));
        assert_eq!(queue.unclaimed.load(Ordering::Acquire), k);
        assert_eq!(reader.failed_knot(), None);
        assert_eq!(reader.knot_count(), nominal.intervals + 1);
        // Work ahead takes knots from the bottom up to the top claims, then there is none left.
        let mut ahead = 0;
        while reader.work_ahead() {
            ahead += 1;
        }
        assert_eq!(ahead, k);
        for j in 0..k {
            let st = reader.knot(j).unwrap();
            assert!(same(st, &batch[j]), "knot {j}");
        }
        assert!(!reader.work_ahead());
    }
}
