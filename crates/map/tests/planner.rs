//! The grid planner: A* equals Dijkstra, admissible heuristic, the seam.

use crate::common;

use cspace_arm::JointKind;
use cspace_collision::Exact;
use cspace_map::{
    Axis, CspaceMap, MapRequest, Progress, build_map, grid_astar, grid_heuristic, grid_step_cost,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

fn neighbours(map: &CspaceMap, i: usize, j: usize) -> Vec<(usize, usize, f64)> {
    let n = map.resolution() as isize;
    let mut out = Vec::new();
    for di in -1isize..=1 {
        for dj in -1isize..=1 {
            if di == 0 && dj == 0 {
                continue;
            }
            let (a, b) = (i as isize + di, j as isize + dj);
            let wrap = |v: isize, axis: usize| {
                if map.axes()[axis].is_periodic() {
                    Some(v.rem_euclid(n))
                } else if (0..n).contains(&v) {
                    Some(v)
                } else {
                    None
                }
            };
            if let (Some(a), Some(b)) = (wrap(a, 0), wrap(b, 1))
                && !map.collides2(a as usize, b as usize)
            {
                out.push((a as usize, b as usize, grid_step_cost(map, di, dj)));
            }
        }
    }
    out
}

/// Plain Dijkstra from `source` over the free cells: distances to every cell.
fn dijkstra(map: &CspaceMap, source: [usize; 2]) -> Vec<f64> {
    let n = map.resolution();
    let mut dist = vec![f64::INFINITY; n * n];
    let mut heap = BinaryHeap::new();
    dist[source[0] * n + source[1]] = 0.0;
    // Distances as ordered bits (non-negative f64s order like their bit patterns).
    heap.push(Reverse((0u64, source[0] * n + source[1])));
    while let Some(Reverse((d, c))) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[c] {
            continue;
        }
        for (a, b, w) in neighbours(map, c / n, c % n) {
            let nd = d + w;
            if nd < dist[a * n + b] {
                dist[a * n + b] = nd;
                heap.push(Reverse((nd.to_bits(), a * n + b)));
            }
        }
    }
    dist
}

fn random_map(rng: &mut ChaCha8Rng, n: usize, limited: bool, density: f64) -> CspaceMap {
    let kind1 = if limited {
        JointKind::Limited { lo: -1.0, hi: 2.5 }
    } else {
        JointKind::Wrapping
    };
    let axes = vec![
        Axis {
            joint: 0,
            kind: JointKind::Wrapping,
        },
        Axis {
            joint: 1,
            kind: kind1,
        },
    ];
    let mut map = CspaceMap::new_free(n, axes, vec![0.0, 0.0]);
    for i in 0..n {
        for j in 0..n {
            if rng.random_bool(density) {
                map.set(&[i, j], true);
            }
        }
    }
    map
}

#[test]
fn astar_lengths_equal_dijkstra_and_the_heuristic_is_admissible() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for round in 0..30 {
        let n = rng.random_range(5..40);
        let map = random_map(&mut rng, n, round % 3 == 0, 0.3);
        let free: Vec<[usize; 2]> = map
            .iter()
            .filter(|(_, c)| !c)
            .map(|(idx, _)| [idx[0], idx[1]])
            .collect();
        if free.len() < 2 {
            continue;
        }
        let goal = free[rng.random_range(0..free.len())];
        let dist = dijkstra(&map, goal);
        // Admissible: never above the true distance to the goal, from any cell.
        for &c in &free {
            let d = dist[c[0] * n + c[1]];
            assert!(grid_heuristic(&map, c, goal) <= d + 1e-12, "h > d at {c:?}");
        }
        for _ in 0..10 {
            let start = free[rng.random_range(0..free.len())];
            let d = dist[start[0] * n + start[1]];
            match grid_astar(&map, start, goal).expect("2-D") {
                None => assert!(d.is_infinite(), "A* found nothing, Dijkstra {d}"),
                Some(p) => {
                    assert!(
                        (p.length - d).abs() < 1e-9,
                        "A* {} vs Dijkstra {d}",
                        p.length
                    );
                    assert_eq!(p.cells[0], start);
                    assert_eq!(*p.cells.last().expect("cells"), goal);
                    // The path is 8-connected through free cells and its length adds up.
                    let mut sum = 0.0;
                    for w in p.cells.windows(2) {
                        assert!(!map.collides(&w[1]));
                        let di = map.axes()[0].cell_delta(w[0][0], w[1][0], n);
                        let dj = map.axes()[1].cell_delta(w[0][1], w[1][1], n);
                        assert!(di.abs() <= 1 && dj.abs() <= 1 && (di, dj) != (0, 0));
                        sum += grid_step_cost(&map, di, dj);
                    }
                    assert!((sum - p.length).abs() < 1e-9);
                    assert_eq!(p.configurations.len(), p.cells.len());
                }
            }
        }
    }
}

#[test]
fn the_only_way_crosses_the_seam() {
    // A wall of colliding cells at θ1 index 10 on a 40-cell periodic axis: from row 5 to
    // row 15 the planner must go down through 0 and wrap round to 39.
    let axes = vec![
        Axis {
            joint: 0,
            kind: JointKind::Wrapping
        };
        2
    ];
    let n = 40;
    let mut map = CspaceMap::new_free(n, axes, vec![0.0, 0.0]);
    for j in 0..n {
        map.set(&[10, j], true);
    }
    let p = grid_astar(&map, [5, 7], [15, 7])
        .expect("2-D")
        .expect("path");
    assert!(p.cells.iter().any(|c| c[0] == 0) && p.cells.iter().any(|c| c[0] == n - 1));
    let h = std::f64::consts::TAU / n as f64;
    assert!((p.length - 30.0 * h).abs() < 1e-9, "{}", p.length);
    // On a limited axis the same wall cannot be passed.
    let axes = vec![
        Axis {
            joint: 0,
            kind: JointKind::Limited { lo: 0.0, hi: 3.0 },
        },
        Axis {
            joint: 1,
            kind: JointKind::Wrapping,
        },
    ];
    let mut map = CspaceMap::new_free(n, axes, vec![0.0, 0.0]);
    for j in 0..n {
        map.set(&[10, j], true);
    }
    assert!(grid_astar(&map, [5, 7], [15, 7]).expect("2-D").is_none());
    // Colliding ends: no path.
    assert!(grid_astar(&map, [10, 0], [15, 7]).expect("2-D").is_none());
    assert!(grid_astar(&map, [40, 0], [15, 7]).is_err());
}

#[test]
fn plans_on_the_seed_map() {
    let exact = Exact::new(common::seed_world());
    let map = build_map(&exact, &MapRequest::new(256).progress(Progress::Hidden)).expect("map");
    let start = map
        .nearest_cell(&[std::f64::consts::FRAC_PI_2; 2])
        .expect("cell");
    let goal = map.nearest_cell(&[std::f64::consts::PI; 2]).expect("cell");
    let p = grid_astar(&map, [start[0], start[1]], [goal[0], goal[1]])
        .expect("2-D")
        .expect("the seed scene's start and goal connect");
    // Every waypoint is free under the exact checker.
    use cspace_collision::CollisionChecker;
    for q in &p.configurations {
        assert!(!exact.collides(q));
    }
    assert!(p.length >= grid_heuristic(&map, [start[0], start[1]], [goal[0], goal[1]]));
}
