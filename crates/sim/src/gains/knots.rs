//! `F`, `G` of eq. (12)-(13) at the nominal's knots, from the dual-number linearization of the
//! inverse dynamics at the tabulated `(q0, qd0, qdd0)`
//! ([`Workspace::state_space_at_acceleration`]: at a knot `qdd0` is known, so no forward
//! dynamics is needed to recover it).
//!
//! The knots are independent, so they can be split over threads (`std::thread::scope`, one
//! workspace per thread); the result does not depend on the thread count.

use dynamics::{Model, Workspace};
use sweep::Stage;

use crate::error::{Result, SimError};
use crate::nominal::Nominal;

/// Stages with `F`, `G` at every knot of `nominal` (`H` blocks zero), on `threads` threads
/// (at least 1; contiguous chunks of knots, each thread with its own workspace).
pub(super) fn knot_stages(model: &Model, nominal: &Nominal, threads: usize) -> Result<Vec<Stage>> {
    let n = nominal.n;
    let nk = nominal.intervals + 1;
    let mut stages: Vec<Stage> = (0..nk).map(|_| Stage::zeros(2 * n, n)).collect();
    let run = |first: usize, chunk: &mut [Stage]| -> Result<()> {
        let mut ws = Workspace::new(model);
        for (i, st) in chunk.iter_mut().enumerate() {
            let k = first + i;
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
