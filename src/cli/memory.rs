//! How much memory a run may still take, so that a size that cannot fit is refused with a
//! message before anything is allocated, rather than aborting the process halfway (a failed
//! allocation aborts; it cannot be caught).
//!
//! The room is the least of: the address-space limit (`ulimit -v`, `RLIMIT_AS`) less what the
//! process maps now, the data limit (`ulimit -d`, `RLIMIT_DATA`) less the same, and the
//! machine's RAM plus swap. What is free right now is not counted: it changes from second to
//! second, and a run that does not fit it may still finish.

use super::error::{CliResult, bad_input};

/// The room left and what bounds it.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// Bytes this process may still allocate.
    pub bytes: u128,
    /// What sets it, for messages (`the address-space limit (ulimit -v)`).
    pub bound: &'static str,
}

/// The value after `key:` in a `/proc` status-style text, in bytes (`kB` = 1024 there).
fn proc_field(text: &str, key: &str) -> Option<u128> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    let rest = line[key.len()..].trim_start_matches(':').trim();
    let kb: u128 = rest.split_whitespace().next()?.parse().ok()?;
    Some(kb * 1024)
}

/// The room of this process now; `None` when nothing bounds it that can be read.
pub fn room() -> Option<Room> {
    let mut best: Option<Room> = None;
    let mut consider = |bytes: u128, bound: &'static str| {
        if best.as_ref().is_none_or(|b| bytes < b.bytes) {
            best = Some(Room { bytes, bound });
        }
    };
    #[cfg(unix)]
    {
        use rustix::process::{Resource, getrlimit};
        // What the process maps now: the limits count it.
        let mapped = std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| proc_field(&s, "VmSize"))
            .unwrap_or(0);
        for (resource, bound) in [
            (Resource::As, "the address-space limit (ulimit -v)"),
            (Resource::Data, "the data-size limit (ulimit -d)"),
        ] {
            if let Some(limit) = getrlimit(resource).current {
                consider(u128::from(limit).saturating_sub(mapped), bound);
            }
        }
    }
    if let Ok(info) = std::fs::read_to_string("/proc/meminfo")
        && let Some(total) = proc_field(&info, "MemTotal")
    {
        let swap = proc_field(&info, "SwapTotal").unwrap_or(0);
        consider(total + swap, "the machine's memory (RAM and swap)");
    }
    best
}

/// Refuses (bad input, exit 2) a run whose estimate `needed` does not fit in `room`: `what`
/// says what the bytes are for, `fix` what to lower.
pub fn check_room(room: Option<&Room>, what: &str, needed: u128, fix: &str) -> CliResult<()> {
    match room {
        Some(r) if needed > r.bytes => Err(bad_input(format!(
            "{what} would need about {}, more than this process may take ({} leaves {}): {fix}",
            cspace_map::human_bytes(needed),
            r.bound,
            cspace_map::human_bytes(r.bytes)
        ))),
        _ => Ok(()),
    }
}

/// Bytes per roadmap node beyond its neighbours: the node, its configuration, the graph's
/// and the kd-tree's entries and the sampler's bookkeeping (measured: about 200 B for a
/// 2-joint arm).
const NODE_BYTES: u128 = 256;
/// Bytes per joint and node (the configuration, in the node and in the kd-tree).
const JOINT_BYTES: u128 = 16;
/// Bytes per neighbour and node: the graph's edge entry and the neighbour lists built while
/// connecting (measured: about 26 B for PRM with k = 10, 31 B for PRM* with k ≈ 49).
const NEIGHBOUR_BYTES: u128 = 32;

/// An upper estimate of the memory a roadmap of `samples` nodes with `k` neighbours each
/// takes for an arm of `dof` joints, while it is built (measured with `/usr/bin/time -v` on
/// `scenes/seed.toml`: 458 B per node for PRM with k = 10, 1.7 kB for PRM* at 150 000 nodes;
/// this gives 608 B and 1.9 kB).
pub fn roadmap_bytes(samples: usize, k: usize, dof: usize) -> u128 {
    (samples as u128)
        .saturating_mul(NODE_BYTES + JOINT_BYTES * dof as u128 + NEIGHBOUR_BYTES * k as u128)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_fields_are_read_in_kib() {
        let text = "Name:\tcspace\nVmPeak:\t  100 kB\nVmSize:\t   2048 kB\n";
        assert_eq!(proc_field(text, "VmSize"), Some(2048 * 1024));
        assert_eq!(proc_field(text, "VmRSS"), None);
    }

    #[test]
    fn a_run_over_the_room_is_refused_naming_the_bound() {
        let room = Room {
            bytes: 3 << 30,
            bound: "the address-space limit (ulimit -v)",
        };
        let needed = roadmap_bytes(10_000_000, 10, 2);
        assert!(needed > room.bytes, "10 M nodes need more than 3 GiB");
        let err = check_room(
            Some(&room),
            "--samples 10000000: the roadmap",
            needed,
            "lower it",
        )
        .expect_err("refused");
        let msg = err.to_string();
        assert!(msg.contains("ulimit -v"), "{msg}");
        assert!(msg.contains("3.00 GiB"), "{msg}");
        assert!(check_room(Some(&room), "x", 1 << 20, "y").is_ok());
        assert!(check_room(None, "x", u128::MAX, "y").is_ok());
    }
}
