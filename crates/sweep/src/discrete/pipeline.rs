//! The discrete sweep with the periods' ZOH discretizations shared with helper threads.
//!
//! A period's discretization (module `zoh`) depends on the stage model only, not on the
//! recursion, so helpers can compute periods ahead of it. Each helper claims the next period
//! (from `t_f` down, the order the recursion reads them) and puts its discretization on a board
//! of [`BOARD`] slots. The recursion's thread takes each period from the board when it reaches
//! it; while the one it needs is still being computed, it does the stage model's work ahead
//! ([`StageModel::work_ahead`]: a streamed table's knots from the bottom, which no thread needs
//! soon) or else claims and computes the next unclaimed period itself, so it never idles while
//! work is left and the work splits by speed. A
//! period a helper claimed but has not delivered within [`STOP_WAITING`], with nothing left to
//! claim, the recursion's thread computes as well (a helper that lost its CPU delays it by no
//! more). Every period is computed from the same stage values by the same integrator, so the
//! gains do not depend on the number of helpers or on who computed which period, bit for bit,
//! provided the helpers' models evaluate exactly the stages of the main model.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use super::{Checked, Recursion};
use crate::error::SweepError;
use crate::linalg::LinAlg;
use crate::model::{StageModel, Terminal};
use crate::options::SweepOptions;
use crate::schedule::GainSchedule;
use crate::zoh::{Discretizer, Zoh};

/// Slots on the board: how far (in periods) the helpers may run ahead of the recursion.
const BOARD: usize = 32;

/// How long the recursion's thread waits for a period a helper has claimed (with nothing left to
/// claim itself) before computing it too.
const STOP_WAITING: Duration = Duration::from_micros(50);

/// One board slot: the discretization of the period its cell says was delivered, or the error
/// its stage evaluation gave.
struct Slot<B: LinAlg> {
    zoh: Box<Zoh<B>>,
    err: Option<SweepError>,
}

/// A slot and, readable without its lock, `j + 1` for the period `j` it last received (`0`:
/// none yet). The recursion's thread polls it while it waits (polling the lock moved the line
/// between the cores at every poll). Aligned to two cache lines so that neighbouring slots do
/// not share one.
#[repr(align(128))]
struct SlotCell<B: LinAlg> {
    delivered: AtomicUsize,
    slot: Mutex<Slot<B>>,
}

/// The periods shared by the recursion's thread and the helpers.
struct Board<B: LinAlg> {
    slots: Vec<SlotCell<B>>,
    /// Periods not claimed yet: `0 .. unclaimed`; the next claim is `unclaimed - 1`.
    unclaimed: AtomicUsize,
    /// The period the recursion needs next (all above it are consumed).
    needed: AtomicUsize,
    /// Set when the recursion is over (done or failed): helpers stop.
    done: AtomicBool,
}

impl<B: LinAlg> Board<B> {
    fn new(periods: usize, n: usize, m: usize) -> Self {
        Self {
            slots: (0..BOARD.min(periods))
                .map(|_| SlotCell {
                    delivered: AtomicUsize::new(0),
                    slot: Mutex::new(Slot {
                        zoh: Box::new(Zoh::new(n, m)),
                        err: None,
                    }),
                })
                .collect(),
            unclaimed: AtomicUsize::new(periods),
            needed: AtomicUsize::new(periods.saturating_sub(1)),
            done: AtomicBool::new(false),
        }
    }

    fn slot(&self, j: usize) -> MutexGuard<'_, Slot<B>> {
        // A panic while a slot was held leaves valid matrices (at worst a period marked as not
        // delivered): the data stay usable.
        self.slots[j % self.slots.len()]
            .slot
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// Whether period `j` is on its slot (then [`Board::slot`] holds it).
    fn delivered(&self, j: usize) -> bool {
        self.slots[j % self.slots.len()]
            .delivered
            .load(Ordering::Acquire)
            == j + 1
    }

    /// The next period to compute, if one is left whose slot the recursion has released (the
    /// slot of `j` held `j + BOARD`, consumed once the recursion needs a period below it).
    fn claim(&self) -> Option<usize> {
        // `needed` only decreases: a stale value makes the test stricter, never wrong.
        let needed = self.needed.load(Ordering::Acquire);
        let len = self.slots.len();
        self.unclaimed
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |u| {
                u.checked_sub(1).filter(|&j| j + len > needed)
            })
            .ok()
            .map(|u| u - 1)
    }

    /// Puts the outcome of period `j` on its slot: on success, `zoh` and the slot's box are
    /// exchanged (the caller gets the slot's old, consumed matrices to write next).
    fn deliver(&self, j: usize, outcome: Result<(), SweepError>, zoh: &mut Box<Zoh<B>>) {
        let mut slot = self.slot(j);
        match outcome {
            Ok(()) => {
                std::mem::swap(&mut slot.zoh, zoh);
                slot.err = None;
            }
            Err(e) => slot.err = Some(e),
        }
        self.slots[j % self.slots.len()]
            .delivered
            .store(j + 1, Ordering::Release);
    }
}

/// Sets `done` when the recursion ends, however it ends (so the helpers stop).
struct Finish<'b>(&'b AtomicBool);

impl Drop for Finish<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// A helper's loop: claims and discretizes periods until none is left or the recursion is over.
fn help<B: LinAlg, H: StageModel + ?Sized>(board: &Board<B>, mut periods: Discretizer<'_, B, H>) {
    while !board.done.load(Ordering::Acquire) {
        match board.claim() {
            Some(j) => {
                let outcome = periods.period(j);
                board.deliver(j, outcome, &mut periods.zoh.out);
            }
            None if board.unclaimed.load(Ordering::Acquire) == 0 => break,
            // Ahead of the recursion by a whole board: let it run.
            None => std::thread::yield_now(),
        }
    }
}

/// The discrete sweep on backend `B` with one helper thread per model in `helpers` (each must
/// evaluate the stages of `model` exactly; checked: the same dimensions).
pub(crate) fn run<B, Mdl, H>(
    model: &mut Mdl,
    helpers: &mut [H],
    terminal: &Terminal,
    grid: &[f64],
    opts: &SweepOptions,
) -> Result<GainSchedule, SweepError>
where
    B: LinAlg,
    B::Mat: Send,
    Mdl: StageModel + ?Sized,
    H: StageModel + Send,
{
    let dims = model.dims();
    if let Some(hm) = helpers.iter().find(|hm| hm.dims() != dims) {
        return Err(SweepError::InvalidOptions(format!(
            "helper model dims {:?} differ from the model's {dims:?}",
            hm.dims()
        )));
    }
    // The problem is checked before any thread starts; the recursion's state (the schedule's
    // 2 x 2,001 matrices for the PUMA-560) is allocated while the helpers start.
    let problem = Checked::new(&*model, terminal, grid, opts)?;
    let steps = opts.steps_for(problem.h);
    let periods = grid.len() - 1;
    let board = Board::<B>::new(periods, dims.0, dims.1);
    std::thread::scope(|s| {
        let handles: Vec<_> = helpers
            .iter_mut()
            .map(|hm| {
                let board = &board;
                s.spawn(move || help(board, Discretizer::new(hm, grid, steps)))
            })
            .collect();
        let result = {
            let _finish = Finish(&board.done);
            let mut rec = Recursion::<B>::new(problem, terminal, grid, opts, false);
            recurse(&mut rec, &board, Discretizer::new(model, grid, steps), grid)
                .map(|()| rec.finish().0)
        };
        // A helper that panicked delivered nothing the recursion used: it computed those periods
        // itself (after the wait), so a panic there does not change the result.
        for h in handles {
            let _ = h.join();
        }
        result
    })
}

/// The recursion's thread: every period from the board, or computed here.
fn recurse<B: LinAlg, Mdl: StageModel + ?Sized>(
    rec: &mut Recursion<'_, B>,
    board: &Board<B>,
    mut periods: Discretizer<'_, B, Mdl>,
    grid: &[f64],
) -> Result<(), SweepError> {
    for idx in (0..grid.len() - 1).rev() {
        let mut waiting_since: Option<Instant> = None;
        loop {
            if board.delivered(idx) {
                let mut slot = board.slot(idx);
                if let Some(e) = slot.err.take() {
                    return Err(e);
                }
                rec.step(idx, grid[idx], &slot.zoh)?;
                break;
            }
            // Work while the period is being discretized: first knots or the like that the
            // stage model will need later (no thread waits for them soon), then periods ahead.
            if board.unclaimed.load(Ordering::Acquire) <= idx && periods.ev.model.work_ahead() {
                continue;
            }
            if let Some(j) = board.claim() {
                let outcome = periods.period(j);
                if j == idx {
                    outcome?;
                    rec.step(idx, grid[idx], &periods.zoh.out)?;
                    break;
                }
                board.deliver(j, outcome, &mut periods.zoh.out);
                continue;
            }
            let since = *waiting_since.get_or_insert_with(Instant::now);
            if since.elapsed() > STOP_WAITING {
                periods.period(idx)?;
                rec.step(idx, grid[idx], &periods.zoh.out)?;
                break;
            }
            std::hint::spin_loop();
        }
        board.needed.store(idx.saturating_sub(1), Ordering::Release);
    }
    Ok(())
}
