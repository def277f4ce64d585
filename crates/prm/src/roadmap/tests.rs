//! The build's termination polling between its phases.

use super::build;
use crate::{EdgeMode, PlanError, PlanningSpace, PrmParams, Stop, Termination};
use cspace_arm::PlanarArm;
use cspace_collision::{Observer, Progress};
use nalgebra::Point2;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Cancels `termination` once `at` work units have been reported (the milestones come first:
/// `at = samples` cancels right after sampling, before the neighbour search) and from then on
/// counts the validity's calls in `after`.
struct CancelAt {
    at: u64,
    done: AtomicU64,
    termination: Termination,
    counting: Arc<AtomicBool>,
}

impl Observer for CancelAt {
    fn inc(&self, units: u64) {
        if self.done.fetch_add(units, Ordering::SeqCst) + units >= self.at {
            self.termination.cancel();
            self.counting.store(true, Ordering::SeqCst);
        }
    }
}

/// A cancel flag alone (no deadline, no cap) set between sampling and the edge checks stops a
/// two-thread build in its neighbour search, without checking an edge. Before that phase
/// polled the termination the cancel went unnoticed until the edge checks, seconds later on a
/// big roadmap (Python's Ctrl-C test), and the flag was thought to need a deadline beside it.
#[test]
fn a_cancel_flag_alone_stops_a_two_thread_build_in_its_neighbour_search() {
    let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![0.5, 0.5]).expect("arm");
    let counting = Arc::new(AtomicBool::new(false));
    let after = Arc::new(AtomicU64::new(0));
    let validity = {
        let (counting, after) = (counting.clone(), after.clone());
        move |q: &[f64]| {
            if counting.load(Ordering::SeqCst) {
                after.fetch_add(1, Ordering::SeqCst);
            }
            (q[0] - 3.0).abs() > 0.3
        }
    };
    let space = PlanningSpace::new(&arm, &validity);
    let samples = 4000;
    let params = PrmParams {
        samples,
        edges: EdgeMode::discrete(),
        ..PrmParams::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("pool");
    // Uncancelled, the same build checks its edges.
    let whole = pool
        .install(|| build(space, &params, &Termination::never(), &Progress::Hidden))
        .expect("build");
    assert!(whole.edge_count() > samples);

    let termination = Termination::never().with_cancel_flag(Arc::new(AtomicBool::new(false)));
    let progress = Progress::to(CancelAt {
        at: samples as u64,
        done: AtomicU64::new(0),
        termination: termination.clone(),
        counting: counting.clone(),
    });
    let err = pool
        .install(|| build(space, &params, &termination, &progress))
        .expect_err("cancelled");
    assert!(
        matches!(
            err,
            PlanError::Terminated {
                stop: Stop::Cancelled,
                during: "finding neighbours"
            }
        ),
        "{err:?}"
    );
    assert!(counting.load(Ordering::SeqCst), "cancelled after sampling");
    assert_eq!(after.load(Ordering::SeqCst), 0, "no edge was checked");
}
