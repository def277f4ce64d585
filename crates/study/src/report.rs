//! `study.md`: the report of one run, figure by figure, with the study's bugs and its argument
//! for PRM measured.

use crate::cost::CostRow;
use crate::figures::format_ms as ms;
use crate::setup::{StudyOptions, StudySetup, pct};
use crate::sweep::StudySweep;
use serde::Serialize;
use std::f64::consts::PI;

/// The data of `study.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyData {
    /// Every file written beside `study.md` and `study.json`.
    pub figures: Vec<String>,
    /// Milliseconds of the study's sweeps at resolutions 25 and 100 (tree at depth 4, `(r+1)²`
    /// configurations) and of the exact 512² C-space map.
    pub sweep_ms: std::collections::BTreeMap<String, f64>,
    /// The cost growth.
    pub cost_growth: Vec<CostRow>,
    /// Free fractions: of the study's sweeps (`sweep_25`, `sweep_100`), of the tree's 512² map
    /// (`tree_512`), of the exact 512² map (`exact_512`), and PRM's estimates (`prm_100`, …).
    pub free_fraction: std::collections::BTreeMap<String, f64>,
}

/// What the report quotes besides the data.
pub(crate) struct Facts<'a> {
    pub sweeps: &'a [StudySweep],
    pub empty_free: f64,
    pub task_free: usize,
    pub task_blocked: usize,
    pub example_colliding: Vec<bool>,
    pub other_colliding: Vec<bool>,
}

/// "link 2 collides (drawn red)", or "no link collides".
fn colliding_text(colliding: &[bool]) -> String {
    let links: Vec<String> = colliding
        .iter()
        .enumerate()
        .filter(|(_, c)| **c)
        .map(|(i, _)| format!("link {}", i + 1))
        .collect();
    if links.is_empty() {
        "no link collides".to_string()
    } else {
        format!("{} collides (drawn red)", links.join(" and "))
    }
}

/// `study.md`: the figures in the study's order, each with what the study did, what cspace
/// computes and what differs; the study's bugs; the measured argument for PRM.
pub(crate) fn report(
    data: &StudyData,
    facts: &Facts<'_>,
    setup: &StudySetup,
    options: &StudyOptions,
) -> String {
    let f = &data.free_fraction;
    let get = |k: &str| f.get(k).copied().unwrap_or(f64::NAN);
    let t = |k: &str| data.sweep_ms.get(k).copied().unwrap_or(f64::NAN);
    let s25 = &facts.sweeps[0];
    let s100 = &facts.sweeps[1];
    let example = colliding_text(&facts.example_colliding);
    let other = colliding_text(&facts.other_colliding);
    let reach = facts.task_free + facts.task_blocked;
    let blocked = facts.task_blocked as f64 / reach.max(1) as f64;
    let mut md = String::new();
    md.push_str(
        "# The study, reproduced\n\n\
Written by `cspace study`. Every figure of the original study (*Week 9: Configuration Space*) at \
the study's own settings: its arm (base (0.5, 0.5), two 0.25 m links, **absolute** angles: its \
code places the second link with `cos(theta2)`), its default obstacles (three discs), its circle \
tree at depth 4 (levels 1–4: 1, 2, 4 and 8 circles per link, leaves of radius L/16) and its \
sweep (every joint through `0:(2*pi)/resolution:2*pi`, so resolution + 1 values, both 0 and 2π). \
Where the study was wrong or ambiguous the corrected picture is beside it. Times are from this \
run on this machine.\n\n",
    );
    md.push_str(
        "## Collision detection\n\n\
### Figure 1: generating the circles\n\n\
![The circles of one link at depths 1 to 4](fig1-circles.png)\n\n\
- **Study:** a circle with the link as its diameter, then two on the halves, recursively \
(`limb_collision_circles`), 4 levels deep: 1, 2, 4, 8 circles.\n\
- **cspace:** `CircleTree` numbers depth the same way (depth 1 = the root alone, depth d has \
2^(d−1) leaves of radius L/2^d); the default is the study's depth 4. A contact is reported only \
within L/2^d = L/16 of the link (here 0.25/16 = 0.015625 m).\n\
- **Differs:** nothing in the geometry. The study's lookup of a level's circles is broken (see \
the bugs below); cspace descends from the root.\n\n\
### Figure 2: the start\n\n\
![The arm at (π/2, π/2), no obstacles](fig2-start.png)\n\n\
- **Study:** the arm from (0.5, 0.5) pointing up at (π/2, π/2), in an empty 1 × 1 m workspace.\n\
- **cspace:** the same; `cspace explore --empty` opens the explorer this way.\n\n\
### Figure 3: adding obstacles\n\n\
![Adding a disc: the centre, then the radius; then the study's three default discs](fig3-obstacles.png)\n\n\
- **Study:** \"A demonstration of adding obstacles to our cartesian space\": discs drawn with \
the mouse (`user_obstacle_draw` on a click, `mouse_move` while the pointer moves: a click \
places the centre, a line follows the pointer, a second click sets the radius); without any, a \
default set of three discs was meant to apply.\n\
- **cspace:** the placing as the study's handlers do it, for the third default disc: the \
centre, then the line to the pointer that sets the radius (with the disc it would make \
outlined, which the study does not draw), and the three default discs (the seed scene). The explorer's *Circle* tool \
draws discs the same way, and its *Study obstacles* button loads the defaults.\n\
- **Differs:** in the study the defaults never applied (the fallback bug below).\n\n\
### Figure 4\n\n\
The study has no Figure 4: its numbering jumps from Figure 3 to Figure 5. cspace keeps the \
study's numbers.\n\n\
### Figure 5: the detectors on the arm\n\n\
![All four levels of circles on the arm](fig5-detectors.png)\n\n\
- **Study:** every circle of both links, 15 per link, outlined in green (`'EdgeColor', 'green'`).\n\
- **cspace:** the same circles from `CircleTree::circles`, one colour per level (none a link's \
colour, none red: red means collision here as in the study), the coarse levels under the links \
and the leaves, the circles that decide, over them.\n\n",
    );
    md.push_str(&format!(
        "## The task and configuration spaces\n\n\
### Figure 6: the task space\n\n\
![The study's task space at resolutions 25 and 100](fig6-taskspace-sweep.png)\n\n\
![The exact three-class task space](fig6-taskspace-exact.png)\n\n\
- **Study:** a blue dot at the end effector of every free configuration of its sweep, at \
resolution 25 ({n25} configurations) and 100 ({n100}).\n\
- **cspace:** the same dots (circle tree at depth 4: {f25} and {f100} of the configurations \
free), and beside them the exact task space from inverse kinematics: each pixel free (some \
collision-free configuration reaches it), blocked (every configuration that reaches it collides) \
or unreachable.\n\
- **Differs:** the study noted the ambiguity itself: without additional processing its map \
will \"show some areas as both collision-free and collided\". A point reached by a free and by \
a colliding configuration shows as free, and a blocked point is only a gap between dots. The \
exact map resolves it: {blocked} of the reachable area is blocked.\n\n\
### Figure 7: the configuration space\n\n\
![The study's C-space at resolutions 25 and 100](fig7-cspace-sweep.png)\n\n\
![The exact C-space at 512²](fig7-cspace-exact.png)\n\n\
- **Study:** a red cross per colliding configuration of the sweep, `theta1` along x and \
`theta2` along y, but labelled the other way round.\n\
- **cspace:** the same crosses, labelled as plotted (θ1 across, θ2 up), and the exact map at \
512² ({fx} free; the tree's 512² map: {ft} free, the difference is the tree's margin).\n\
- **Differs:** the labels; and the crosses on the right and top edges repeat those on the left \
and bottom (2π is 0 again: the axes reach a little beyond 0 and 2π so both copies show \
whole).\n\n",
        n25 = s25.samples.len(),
        n100 = s100.samples.len(),
        f25 = pct(s25.free_fraction()),
        f100 = pct(s100.free_fraction()),
        blocked = pct(blocked),
        fx = pct(get("exact_512")),
        ft = pct(get("tree_512")),
    ));
    md.push_str(&format!(
        "## Moving the arm through the three spaces\n\n\
![Figure 8](fig8-workspace.png)\n\n\
![Figure 9](fig9-taskspace.png)\n\n\
![Figure 10](fig10-cspace.png)\n\n\
- **Study:** the arm at (0.5π, 1.55π), a link red when it collides; the end effector as an X in \
the task space; the configuration as a black dot in the C-space. The study's own run failed \
here (`Unrecognized function or variable 'obstacles'`).\n\
- **cspace:** the same three pictures, the colliding link decided by the circle tree at depth \
4: at the example pose {example}. The study never showed a collision (its run stopped first), \
so Figure 8 has a second pose beside the example, (0.5π, π), where {other}: what the study's \
`draw_robot_arm` with obstacles does to a colliding link.\n\n"
    ));
    md.push_str(&format!(
        "## The study's bugs, and what each did to its results\n\n\
1. **The level lookup reads only the deepest level.** `joint_object_collision_check` loops \
`for d = 1:depth` but calls `get_circles_of_depth(circles, depth)` with `depth` (always 4), not \
`d`, and its `elseif depth_collision && depth == 4` is true on the first pass. So every test \
checks the 8 leaves directly and the coarser circles never prune: the verdict (\"some leaf \
touches\") is the one a correct descent gives, since every ancestor of a touching leaf touches \
too, so the figures are unaffected, but the hierarchy buys nothing: all 15 circles are built \
and up to 8 tested for every link and obstacle, where a descent stops at the root for most \
pairs. cspace descends from the root and is tested to give exactly the leaves' verdict.\n\
2. **The default obstacles never apply.** `if length(obstacles)` is true only when obstacles \
*were* drawn, and the branch assigns the defaults to the misspelt `obsstacles`. With nothing \
drawn the study swept an empty world: at resolution 25 that is {empty} free instead of {f25} \
with the defaults; with obstacles drawn they stayed, and a stray variable was set. cspace uses \
the defaults.\n\
3. **The C-space axes are labelled the wrong way round.** `plot(config_space_collisions(1,:), \
config_space_collisions(2,:))` puts θ1 along x, but `xlabel(\"theta2\")` and \
`ylabel(\"thetal\")` say otherwise (Figures 7 and 10). cspace labels θ1 across, θ2 up.\n\
4. **The sweep samples both 0 and 2π.** `0:(2*pi)/resolution:2*pi` has resolution + 1 values, \
and 2π is the same angle as 0: {n25} checks for 625 distinct configurations at 25 \
({dup25} redundant), {n100} for 10 000 at 100, and the duplicated crosses on the edges of \
Figure 7. cspace's maps sample `2πk/N`, `k < N`; `cspace study` keeps the study's sweep to \
reproduce its figures.\n\
5. **\"Up to a minute\" at resolution 100.** The study says resolution 100 \"increases our \
computation time up to a minute\". cspace's sweep at 100 ({n100} configurations, circle tree): \
**{t100}**; at 25: {t25}; the exact 512² map (262 144 cells, row intervals): {t512}.\n\n",
        empty = pct(facts.empty_free),
        f25 = pct(s25.free_fraction()),
        n25 = s25.samples.len(),
        n100 = s100.samples.len(),
        dup25 = s25.samples.len() - 625,
        t100 = ms(t("100")),
        t25 = ms(t("25")),
        t512 = ms(t("512")),
    ));
    argument(&mut md, data, setup, options, get("tree_512"), get);
    md
}

/// The section on the study's argument for PRM.
fn argument(
    md: &mut String,
    data: &StudyData,
    setup: &StudySetup,
    options: &StudyOptions,
    tree_free: f64,
    get: impl Fn(&str) -> f64,
) {
    let turn = data.cost_growth.first().map_or(PI, |r| r.query_turn_rad);
    let r = options.cost_resolution;
    let counts: Vec<String> = options
        .sample_counts
        .iter()
        .map(|c| c.to_string())
        .collect();
    md.push_str(&format!(
        "## The argument for PRM, measured\n\n\
The study's section \"An Alternative: Probablistic Roadmaps (PRM)\" argues that a sweep costs \
resolution^n checks, unfeasible as joints are added, and that a map from random samples is \
\"good enough\" and \"generated far quicker\". What it describes is random sampling of the \
C-space (\"sampling configurations randomly and then marking their collision result\"), not a \
roadmap: no edges join its samples and no query is answered. Both readings are measured here: \
the sampled map the study describes, and PRM proper (a roadmap answering a query).\n\n\
![Random samples over the swept C-space](prm-vs-sweep.png)\n\n\
Uniform random samples (seed {seed}, the circle tree at depth 4) over the tree's 512² sweep of \
the study's arm: the free fraction they estimate is {p100} from 100 samples, {p1000} from 1 000 \
and {p10000} from 10 000, against the sweep's {ft}.\n\n\
![The cost of sweeping against PRM and against sampled maps](sweep-cost.png)\n\n\
**Setup.** Chains of n equal links (total length {len:.3} m, relative angles) among the {obs} \
discs of the cluttered scene (`scenes/clutter7.toml`), every check by the exact back end, one \
thread. **Sweep:** {r} samples per joint, the study's resolution ({r}^n configurations), \
measured where it is predicted to run in under {limit} and fits the memory budget, \
extrapolated otherwise (cells × the per-cell time of the largest measured chain × n / n \
measured) and drawn hollow on a dashed line. **PRM** (certified edges, k = 10, no smoothing) \
from the straight arm pointing right to the straight arm turned by {turn_deg:.2}° about the base \
(every other joint 0): roadmaps of {first}, {second}, … nodes until one solves (at most \
{max}), timed from the first sample to the answer, so every failed roadmap counts; {seeds} \
seeds ({seed}, {seed1}, …), the median drawn with a bar from the fastest to the slowest seed. \
The turn is the largest that the shortest chain's sweep joins to the start (straight left \
first, {straight_left}), and the same query serves every chain: all have the same total length, \
so the straight arm is the same segment in each. **Sampled maps** of {counts} uniform random \
configurations (timed as the fastest of 3 draws), scored on a held-out set of {heldout} other random configurations: the error of \
the free fraction each estimates (against the held-out set's, itself within about \
±{se:.1} percentage points), and the share of the held-out set whose nearest sample \
(wrap-around joint distance) has its verdict. The measured sweeps are scored the same way \
(each held-out configuration classified by its nearest grid point). Times are from one run on a \
machine that other work may share: read them for their growth, not to the millisecond.\n\n",
        seed = options.seed,
        seed1 = options.seed + 1,
        seeds = options.prm_seeds,
        p100 = pct(get("prm_100")),
        p1000 = pct(get("prm_1000")),
        p10000 = pct(get("prm_10000")),
        ft = pct(tree_free),
        len = setup.chain_length,
        obs = setup.clutter.len(),
        limit = ms(options.measure_limit_ms),
        turn_deg = turn.to_degrees(),
        first = options.prm_first_nodes,
        second = options.prm_first_nodes.saturating_mul(2),
        max = options.prm_max_nodes,
        counts = counts.join(", "),
        heldout = options.heldout,
        se = 100.0 * 2.0 * (0.25 / options.heldout.max(1) as f64).sqrt(),
        straight_left = if (turn - PI).abs() < 1e-12 {
            "which it joins"
        } else {
            "which it does not: the first link of a chain of few long links cannot swing past the \
discs beside the base"
        },
    ));
    md.push_str(
        "| joints | configurations | sweep | | sweep joins the ends | PRM median (min–max) | solved | \
largest roadmap |\n|---:|---:|---:|---|---|---:|---:|---:|\n",
    );
    for row in &data.cost_growth {
        let prm = match (row.prm_ms_median, row.prm_ms_min, row.prm_ms_max) {
            (Some(m), Some(lo), Some(hi)) => format!("{} ({} – {})", ms(m), ms(lo), ms(hi)),
            _ => "not run: an end of the query collides".to_string(),
        };
        md.push_str(&format!(
            "| {} | {:.3e} | {} | {} | {} | {prm} | {} of {} | {} |\n",
            row.joints,
            row.cells as f64,
            ms(row.sweep_ms),
            if row.sweep_measured {
                "measured"
            } else {
                "extrapolated"
            },
            match row.sweep_joins {
                Some(true) => "yes",
                Some(false) => "no",
                None => "(not swept)",
            },
            row.prm_solved,
            row.prm_runs,
            row.prm.iter().map(|run| run.nodes).max().unwrap_or(0),
        ));
    }
    md.push_str(
        "\nThe sampled maps against the sweep, per chain (free-fraction error in percentage \
points; *correct*: the share of the held-out set classified correctly):\n\n\
| joints | held-out free | map | configurations | time | free-fraction error | correct |\n\
|---:|---:|---|---:|---:|---:|---:|\n",
    );
    for row in &data.cost_growth {
        for s in &row.sampled {
            md.push_str(&format!(
                "| {} | {} | sampled | {} | {} | {:.2} | {} |\n",
                row.joints,
                pct(row.heldout_free_fraction),
                s.samples,
                ms(s.ms),
                100.0 * s.free_fraction_error,
                pct(s.nearest_correct),
            ));
        }
        if let (Some(f), Some(c)) = (row.sweep_free_fraction, row.sweep_nearest_correct) {
            md.push_str(&format!(
                "| {} | {} | sweep, {r} per joint | {:.3e} | {} | {:.2} | {} |\n",
                row.joints,
                pct(row.heldout_free_fraction),
                row.cells as f64,
                ms(row.sweep_ms),
                100.0 * (f - row.heldout_free_fraction).abs(),
                pct(c),
            ));
        }
    }
    md.push_str(&summary(data, r));
    md.push_str(
        "\nThe data behind this page is in `study.json` (`cost_growth` with every seed's PRM run \
and attempt, `sweep_ms`, `free_fraction`; joint and link numbers there are 1-based like the \
figures' labels).\n",
    );
}

/// What the measurements say, in a few sentences drawn from them.
fn summary(data: &StudyData, r: usize) -> String {
    let rows = &data.cost_growth;
    let mut out = String::from("\n**What it shows.** ");
    if let (Some(first), Some(last)) = (rows.first(), rows.last()) {
        out.push_str(&format!(
            "The sweep at {r} per joint grows from {} at n = {} to {} at n = {}{}. ",
            ms(first.sweep_ms),
            first.joints,
            ms(last.sweep_ms),
            last.joints,
            if last.sweep_measured {
                ""
            } else {
                " (extrapolated)"
            },
        ));
        let prm: Vec<String> = rows
            .iter()
            .filter_map(|row| {
                row.prm_ms_median
                    .map(|m| format!("{} at n = {}", ms(m), row.joints))
            })
            .collect();
        if !prm.is_empty() {
            out.push_str(&format!(
                "PRM's median time to an answer stays within {}: {}. ",
                ms(rows
                    .iter()
                    .filter_map(|row| row.prm_ms_max)
                    .fold(0.0, f64::max)),
                prm.join(", ")
            ));
        }
        let solved: usize = rows.iter().map(|row| row.prm_solved).sum();
        let runs: usize = rows.iter().map(|row| row.prm_runs).sum();
        out.push_str(&format!("It solved {solved} of {runs} runs. "));
        if let Some(big) = last.sampled.last() {
            out.push_str(&format!(
                "A sampled map of {} configurations takes {} at n = {} and classifies {} of the \
held-out configurations correctly (free-fraction error {:.2} points)",
                big.samples,
                ms(big.ms),
                last.joints,
                pct(big.nearest_correct),
                100.0 * big.free_fraction_error,
            ));
            let swept: Vec<String> = rows
                .iter()
                .filter_map(|row| {
                    row.sweep_nearest_correct
                        .map(|c| format!("{} at n = {}", pct(c), row.joints))
                })
                .collect();
            if swept.is_empty() {
                out.push_str(".\n");
            } else {
                out.push_str(&format!(
                    "; the measured sweeps classify {}.\n",
                    swept.join(", ")
                ));
            }
        }
    }
    out
}
