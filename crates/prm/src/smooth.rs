//! Path smoothing by shortcutting.

use crate::{MotionValidator, Path};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Parameters of [`shortcut`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Smoothing {
    /// Random shortcut attempts (after one greedy pass over the waypoints).
    pub iterations: usize,
    /// Seed of the random pairs.
    pub seed: u64,
}

impl Default for Smoothing {
    fn default() -> Self {
        Self {
            iterations: 200,
            seed: 0,
        }
    }
}

/// Shortens `path` by shortcuts re-validated in `v`'s edge mode; never lengthens it.
///
/// First a greedy pass joins each waypoint to the farthest later one it can reach by a valid
/// edge; then `smoothing.iterations` times two random points along the path (seeded) are
/// joined when the edge between them is valid and shorter than the path between them.
/// `length_before_smoothing` keeps the input's length.
///
/// # Example
/// ```
/// use cspace_arm::PlanarArm;
/// use cspace_collision::{Exact, World};
/// use cspace_prm::{EdgeMode, MotionValidator, Path, Smoothing, shortcut};
/// use nalgebra::Point2;
///
/// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
/// let exact = Exact::new(World::new(arm.clone(), vec![]));
/// let mut v = MotionValidator::new(&exact, EdgeMode::Certified)?;
/// let detour = Path::new(&arm.joint_space(), vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 0.0]]);
/// let short = shortcut(&detour, &mut v, &Smoothing::default());
/// assert_eq!(short.configs.len(), 2);
/// assert!((short.length - 2.0).abs() < 1e-12);
/// assert!((short.length_before_smoothing - detour.length).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn shortcut(path: &Path, v: &mut MotionValidator<'_>, smoothing: &Smoothing) -> Path {
    let space = v.space().clone();
    let mut configs = path.configs.clone();
    // Greedy pass.
    let mut i = 0;
    while i + 2 < configs.len() {
        let mut j = configs.len() - 1;
        while j > i + 1 {
            if v.motion_valid(&configs[i], &configs[j]) {
                configs.drain(i + 1..j);
                break;
            }
            j -= 1;
        }
        i += 1;
    }
    // Random shortcuts between points along the path.
    let mut rng = ChaCha8Rng::seed_from_u64(smoothing.seed);
    for _ in 0..smoothing.iterations {
        if configs.len() < 3 {
            break;
        }
        let seg: Vec<f64> = configs
            .windows(2)
            .map(|w| space.distance(&w[0], &w[1]))
            .collect();
        let total: f64 = seg.iter().sum();
        if total <= 0.0 {
            break;
        }
        let mut s1 = rng.random::<f64>() * total;
        let mut s2 = rng.random::<f64>() * total;
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let locate = |s: f64| {
            let mut acc = 0.0;
            for (i, &l) in seg.iter().enumerate() {
                if s <= acc + l || i + 1 == seg.len() {
                    let t = if l > 0.0 {
                        ((s - acc) / l).clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                    return (i, t);
                }
                acc += l;
            }
            (seg.len() - 1, 1.0)
        };
        let (i, ti) = locate(s1);
        let (j, tj) = locate(s2);
        if i == j {
            continue;
        }
        // Points within a hair of a waypoint are the waypoint: the edge validated is then
        // exactly the edge used.
        let snap = |k: usize, t: f64| {
            if t < 1e-9 {
                configs[k].clone()
            } else if t > 1.0 - 1e-9 {
                configs[k + 1].clone()
            } else {
                space.interpolate(&configs[k], &configs[k + 1], t)
            }
        };
        let p1 = snap(i, ti);
        let p2 = snap(j, tj);
        let along = (1.0 - ti) * seg[i] + seg[i + 1..j].iter().sum::<f64>() + tj * seg[j];
        let direct = space.distance(&p1, &p2);
        if direct >= along * (1.0 - 1e-9) {
            continue;
        }
        if !v.motion_valid(&p1, &p2) {
            continue;
        }
        let mut candidate: Vec<Vec<f64>> = configs[..=i].to_vec();
        if p1 != configs[i] {
            candidate.push(p1);
        }
        if p2 != configs[j + 1] {
            candidate.push(p2);
        }
        candidate.extend(configs[j + 1..].iter().cloned());
        if crate::path::path_length(&space, &candidate) < crate::path::path_length(&space, &configs)
        {
            configs = candidate;
        }
    }
    let mut out = Path::new(&space, configs);
    if out.length > path.length {
        // Cannot happen (every change is checked to shorten), but the contract is firm.
        out = Path::new(&space, path.configs.clone());
    }
    out.length_before_smoothing = path.length_before_smoothing;
    out
}
