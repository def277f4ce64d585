//! The arm placed at a configuration, as the trait's whole-configuration methods
//! ([`CollisionChecker::collides`](crate::CollisionChecker::collides),
//! [`report`](crate::CollisionChecker::report)) walk it: every link once, from the base out, in
//! the cheapest form of forward kinematics for the arm's length. All forms give the points of
//! [`PlanarArm::link_poses`] to the last bit, so which one runs changes no verdict.

use crate::CollisionChecker;
use cspace_arm::PlanarArm;
use nalgebra::Point2;

/// Arms of at most this many links are placed on the stack; longer ones in a vector.
const STACK_LINKS: usize = 16;

/// Calls `visit(p)` with the joints of `arm` placed at `q` (the base, then the far end of each
/// of the first `min(dof, q.len())` links) and returns its answer.
///
/// Arms of 2 or 3 links are placed unrolled ([`PlanarArm::link_ends`]), other arms in one go
/// ([`PlanarArm::joint_points_into`]) on the stack or, past [`STACK_LINKS`], link by link
/// ([`PlanarArm::link_poses`]) into a vector: the same points to the last bit.
#[inline(always)]
fn with_joints<R>(arm: &PlanarArm, q: &[f64], visit: impl FnOnce(&[Point2<f64>]) -> R) -> R {
    let base = arm.base();
    let short: [Point2<f64>; 4];
    let mut long: [Point2<f64>; STACK_LINKS + 1];
    let heap: Vec<Point2<f64>>;
    let p: &[Point2<f64>] = if let Ok(q) = <&[f64; 2]>::try_from(q)
        && let Some(e) = arm.link_ends(q)
    {
        short = [base, e[0], e[1], e[1]];
        &short[..3]
    } else if let Ok(q) = <&[f64; 3]>::try_from(q)
        && let Some(e) = arm.link_ends(q)
    {
        short = [base, e[0], e[1], e[2]];
        &short
    } else if q.len().min(arm.dof()) <= STACK_LINKS {
        long = [Point2::origin(); STACK_LINKS + 1];
        let n = arm.joint_points_into(q, &mut long);
        &long[..n + 1]
    } else {
        heap = std::iter::once(base)
            .chain(arm.link_poses(q).map(|l| l.end))
            .collect();
        &heap
    };
    visit(p)
}

/// Calls `visit(k, start, end)` for every link `k` of `arm` placed at `q` (the first
/// `min(dof, q.len())`), from the base out, until it returns `true`; returns whether it did.
/// One call site of `visit`, so that the back end's per-link test inlines into it.
#[inline(always)]
pub(crate) fn any_link(
    arm: &PlanarArm,
    q: &[f64],
    mut visit: impl FnMut(usize, Point2<f64>, Point2<f64>) -> bool,
) -> bool {
    with_joints(arm, q, |p| {
        for k in 0..p.len() - 1 {
            if visit(k, p[k], p[k + 1]) {
                return true;
            }
        }
        false
    })
}

/// Whether some link of `checker`'s arm at `q` touches an obstacle, by
/// [`link_contacts`](CollisionChecker::link_contacts) without a sink: [`any_link`], with arms of
/// 2 and 3 links unrolled into direct calls (every link tested and the verdicts or-ed, without
/// a branch on them, when the checker
/// [`tests_every_link`](CollisionChecker::tests_every_link)) and link 0 taken apart on longer
/// ones (the back end's per-link test is a handful of operations in small worlds, and a call
/// or a branch around it would cost as much).
#[inline(always)]
pub(crate) fn any_link_collides<C: CollisionChecker + ?Sized>(
    checker: &C,
    arm: &PlanarArm,
    q: &[f64],
) -> bool {
    let base = arm.base();
    if let Ok(q2) = <&[f64; 2]>::try_from(q)
        && let Some(e) = arm.link_ends(q2)
    {
        let first = checker.link_contacts(0, base, e[0], None);
        if checker.tests_every_link() {
            return first | checker.link_contacts(1, e[0], e[1], None);
        }
        return first || checker.link_contacts(1, e[0], e[1], None);
    }
    if let Ok(q3) = <&[f64; 3]>::try_from(q)
        && let Some(e) = arm.link_ends(q3)
    {
        let first = checker.link_contacts(0, base, e[0], None);
        if checker.tests_every_link() {
            return first
                | checker.link_contacts(1, e[0], e[1], None)
                | checker.link_contacts(2, e[1], e[2], None);
        }
        return first
            || checker.link_contacts(1, e[0], e[1], None)
            || checker.link_contacts(2, e[1], e[2], None);
    }
    let links = q.len().min(arm.dof());
    if links <= crate::FAST_LINKS {
        let mut p = [Point2::origin(); crate::FAST_LINKS + 1];
        let n = arm.joint_points_into(q, &mut p);
        return walk(checker, &p[..n + 1]);
    }
    if links <= STACK_LINKS {
        let mut p = [Point2::origin(); STACK_LINKS + 1];
        let n = arm.joint_points_into(q, &mut p);
        return walk(checker, &p[..n + 1]);
    }
    arm.link_poses(q)
        .any(|l| checker.link_contacts(l.index, l.start, l.end, None))
}

/// Whether some link of the placed joints `p` touches an obstacle, link 0 apart (back ends
/// answer it from their own table).
#[inline(always)]
fn walk<C: CollisionChecker + ?Sized>(checker: &C, p: &[Point2<f64>]) -> bool {
    let n = p.len() - 1;
    if n == 0 || checker.link_contacts(0, p[0], p[1], None) {
        return n > 0;
    }
    for k in 1..n {
        if checker.link_contacts(k, p[k], p[k + 1], None) {
            return true;
        }
    }
    false
}

/// Calls `visit(i, j, link_i, link_j)` for every pair of non-adjacent links `i < j` of `arm`
/// placed at `q` (each link as `(start, end)`), `i` then `j` increasing, until it returns
/// `true`; returns whether it did. The self-collision pairs.
#[inline]
pub(crate) fn any_pair(
    arm: &PlanarArm,
    q: &[f64],
    mut visit: impl FnMut(usize, usize, Segment, Segment) -> bool,
) -> bool {
    with_joints(arm, q, |p| {
        let n = p.len() - 1;
        for i in 0..n {
            for j in i + 2..n {
                if visit(i, j, (p[i], p[i + 1]), (p[j], p[j + 1])) {
                    return true;
                }
            }
        }
        false
    })
}

/// A link as `(start, end)`.
pub(crate) type Segment = (Point2<f64>, Point2<f64>);
