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
//! knots from the bottom ([`KnotSource::work_ahead`]), which no one needs soon.

use std::cell::{Cell, RefCell};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use dynamics::{Model, Workspace};
use nalgebra::DMatrix;
use sweep::{BoxError, KnotSource, Stage};

use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// `F`, `G` at knot `k` into `st`.
fn linearize_knot(
    model: &Model,
    nominal: &Nominal,
    ws: &mut Workspace,
    k: usize,
    st: &mut Stage,
) -> Result<()> {
    let (q, qd, qdd) = (
        nominal.row(&nominal.q, k),
        nominal.row(&nominal.qd, k),
        nominal.row(&nominal.qdd, k),
    );
    let ss = ws
        .state_space_at_acceleration(model, q, qd, qdd)
        .map_err(|e| {
            SimError::Dynamics(format!("state space at t = {}: {e}", k as f64 * nominal.h))
        })?;
    st.f.copy_from(&ss.f);
    st.g.copy_from(&ss.g);
    Ok(())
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
            linearize_knot(model, nominal, &mut ws, first + i, st)?;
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
            h.join()
                .map_err(|_| SimError::Dynamics("a knot linearization thread panicked".into()))?
        })
    })?;
    Ok(stages)
}

/// The knot linearizations shared by the sweep's thread and helper threads; each knot is computed
/// once, by whichever thread claims it (claims go from the last knot down, the order in which
/// the backward sweep reads them).
pub(super) struct KnotQueue<'a> {
    model: &'a Model,
    nominal: &'a Nominal,
    /// `F`, `G` of each knot once computed (the `H` blocks are empty: the table holds them
    /// constant), or the error message.
    slots: Vec<OnceLock<std::result::Result<Stage, String>>>,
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
    pub(super) fn new(model: &'a Model, nominal: &'a Nominal) -> Self {
        let nk = nominal.intervals + 1;
        Self {
            model,
            nominal,
            slots: (0..nk).map(|_| OnceLock::new()).collect(),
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

    /// Computes claimed knot `k` into its slot.
    fn compute(&self, k: usize, ws: &mut Workspace) {
        // Should the linearization panic, the slot still gets an error (set on unwinding), so
        // the sweep's thread does not wait for it forever.
        let _filled = FillOnUnwind(&self.slots[k]);
        let n = self.nominal.n;
        let mut st = Stage {
            f: DMatrix::zeros(2 * n, 2 * n),
            g: DMatrix::zeros(2 * n, n),
            hxx: DMatrix::zeros(0, 0),
            hxu: DMatrix::zeros(0, 0),
            huu: DMatrix::zeros(0, 0),
        };
        let r = linearize_knot(self.model, self.nominal, ws, k, &mut st)
            .map(|()| st)
            .map_err(|e| match e {
                SimError::Dynamics(msg) => msg,
                other => other.to_string(),
            });
        // The claimant, or the sweep's thread when it stopped waiting for the claimant: both
        // compute the same bits, the first to finish sets the slot.
        let _ = self.slots[k].set(r);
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
            Some(Err(msg)) => Some(SimError::Dynamics(msg.clone())),
            _ => None,
        }
    }
}

/// Sets its slot to an error when dropped empty (a panic between claim and store).
struct FillOnUnwind<'s>(&'s OnceLock<std::result::Result<Stage, String>>);

impl Drop for FillOnUnwind<'_> {
    fn drop(&mut self) {
        let _ = self.0.set(Err("the knot linearization panicked".into()));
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

    fn knot(&self, k: usize) -> std::result::Result<&Stage, BoxError> {
        let q = self.queue;
        let mut waiting_since: Option<Instant> = None;
        loop {
            if let Some(r) = q.slots[k].get() {
                return r.as_ref().map_err(|msg| {
                    self.failed.set(Some(k));
                    msg.clone().into()
                });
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

    /// The sweep's thread gets every knot: one no helper has claimed (computed on demand), and
    /// one a helper claimed but never stores (computed after the wait); both equal the batch
    /// linearization bit for bit.
    #[test]
    fn the_reader_computes_unclaimed_knots_and_those_of_a_stalled_helper() {
        let (_, robot, nominal) = builtin_at_100_hz();
        let batch = knot_stages(&robot.control, &nominal, 1).unwrap();
        let queue = KnotQueue::new(&robot.control, &nominal);
        // A "helper" claims the last knot and stalls.
        let last = queue.claim().unwrap();
        assert_eq!(last, nominal.intervals);
        let reader = queue.reader();
        let start = Instant::now();
        let st = reader.knot(last).unwrap();
        assert!(start.elapsed() >= STOP_WAITING);
        assert_eq!((&st.f, &st.g), (&batch[last].f, &batch[last].g));
        // Knots below are unclaimed: the reader claims down to the one it needs.
        let k = last - 3;
        let st = reader.knot(k).unwrap();
        assert_eq!((&st.f, &st.g), (&batch[k].f, &batch[k].g));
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
            assert_eq!((&st.f, &st.g), (&batch[j].f, &batch[j].g), "knot {j}");
        }
        assert!(!reader.work_ahead());
    }
}
