//! Saving and loading roadmaps (JSON), for multi-query reuse.
//!
//! The file is one JSON object:
//! `{"format": "cspace-roadmap", "version": 1, "fingerprint": "...", "checksum": "<sha256>",
//! "content": {"params": {...}, "joints": [...], "nodes": [[...], ...], "edges": [[a, b,
//! checked], ...], "components": [...], "draws": n, "build_checks": n}}`.
//! The checksum is the SHA-256 of the fingerprint, a zero byte, and the compact JSON of
//! `content` as it stands in the file; loading checks it on those raw bytes before it parses
//! the content, so a damaged or truncated file is refused whole, and cheaply.
//!
//! The checksum detects accidents, not intent: anyone can recompute it. A query answered on a
//! loaded roadmap therefore re-validates its path, node by node and edge by edge, in the
//! roadmap's edge mode before returning it (see [`query`](crate::query)).

use crate::{Edge, Node, PlanError, PrmParams, Roadmap};
use cspace_arm::{JointKind, JointSpace};
use petgraph::graph::{NodeIndex, UnGraph};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::io::{Read, Write};

/// The format name written in every roadmap file.
pub(crate) const ROADMAP_FORMAT: &str = "cspace-roadmap";
/// The format version this crate writes and reads.
pub(crate) const ROADMAP_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
enum Joint {
    Wrapping,
    Limited { lo: f64, hi: f64 },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Content {
    params: PrmParams,
    joints: Vec<Joint>,
    nodes: Vec<Vec<f64>>,
    edges: Vec<(u32, u32, bool)>,
    components: Vec<usize>,
    draws: usize,
    build_checks: u64,
}

#[derive(Serialize)]
#[serde(deny_unknown_fields)]
struct File {
    format: String,
    version: u32,
    fingerprint: String,
    checksum: String,
    content: Content,
}

/// The file with its content unparsed, as it stands in the file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile<'a> {
    format: String,
    version: u32,
    fingerprint: String,
    checksum: String,
    #[serde(borrow)]
    content: &'a serde_json::value::RawValue,
}

fn checksum_of(fingerprint: &str, content: &[u8]) -> String {
    let mut h = Sha256::new();
    h.update(fingerprint.as_bytes());
    h.update([0u8]);
    h.update(content);
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

fn checksum(fingerprint: &str, content: &Content) -> Result<String, PlanError> {
    let bytes = serde_json::to_vec(content).map_err(|e| PlanError::CorruptRoadmap {
        reason: format!("cannot encode the content: {e}"),
    })?;
    Ok(checksum_of(fingerprint, &bytes))
}

impl Roadmap {
    /// Writes the roadmap (nodes, edges, parameters, components, fingerprint, a format version
    /// and a checksum) as JSON to `writer`: `{"format": "cspace-roadmap", "version": 1,
    /// "fingerprint", "checksum", "content"}`.
    ///
    /// # Example
    /// ```
    /// use cspace_arm::PlanarArm;
    /// use cspace_collision::{Exact, World};
    /// use cspace_prm::{Algorithm, PlanError, PlanRequest, Roadmap, build_roadmap};
    /// use nalgebra::Point2;
    ///
    /// let arm = PlanarArm::new(Point2::new(0.0, 0.0), vec![1.0, 1.0])?;
    /// let exact = Exact::new(World::new(arm, vec![]));
    /// let request = PlanRequest::new(Algorithm::Prm { samples: 50, k: 10 });
    /// let mut roadmap = build_roadmap(&exact, &request)?;
    /// roadmap.set_fingerprint("empty-2-link");
    /// let mut bytes = Vec::new();
    /// roadmap.save(&mut bytes)?;
    /// let back = Roadmap::load(bytes.as_slice(), "empty-2-link")?;
    /// assert_eq!(back.edge_count(), roadmap.edge_count());
    /// assert!(matches!(
    ///     Roadmap::load(bytes.as_slice(), "another scene"),
    ///     Err(PlanError::FingerprintMismatch { .. })
    /// ));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn save<W: Write>(&self, mut writer: W) -> Result<(), PlanError> {
        let content = Content {
            params: self.params.clone(),
            joints: self
                .space
                .joints()
                .iter()
                .map(|j| match *j {
                    JointKind::Wrapping => Joint::Wrapping,
                    JointKind::Limited { lo, hi } => Joint::Limited { lo, hi },
                })
                .collect(),
            nodes: self.graph.node_weights().map(|n| n.q.clone()).collect(),
            edges: self
                .graph
                .edge_indices()
                .filter_map(|e| {
                    let (a, b) = self.graph.edge_endpoints(e)?;
                    Some((a.index() as u32, b.index() as u32, self.graph[e].checked))
                })
                .collect(),
            components: self.components.clone(),
            draws: self.draws,
            build_checks: self.build_checks,
        };
        let file = File {
            format: ROADMAP_FORMAT.to_string(),
            version: ROADMAP_VERSION,
            fingerprint: self.fingerprint.clone(),
            checksum: checksum(&self.fingerprint, &content)?,
            content,
        };
        serde_json::to_writer(&mut writer, &file).map_err(|e| match e.io_error_kind() {
            Some(kind) => PlanError::Io(std::io::Error::new(kind, e)),
            None => PlanError::CorruptRoadmap {
                reason: e.to_string(),
            },
        })?;
        writer.flush()?;
        Ok(())
    }

    /// Reads a roadmap written by [`save`](Self::save), refusing it unless its fingerprint is
    /// `expected_fingerprint` ([`PlanError::FingerprintMismatch`]) and it is whole
    /// ([`PlanError::CorruptRoadmap`]: bad JSON, truncated, wrong checksum or version,
    /// inconsistent content).
    pub fn load<R: Read>(mut reader: R, expected_fingerprint: &str) -> Result<Self, PlanError> {
        let corrupt = |reason: String| PlanError::CorruptRoadmap { reason };
        let mut text = Vec::new();
        reader.read_to_end(&mut text)?;
        let file: RawFile<'_> =
            serde_json::from_slice(&text).map_err(|e| corrupt(e.to_string()))?;
        if file.format != ROADMAP_FORMAT {
            return Err(corrupt(format!(
                "format `{}` is not `{ROADMAP_FORMAT}`",
                file.format
            )));
        }
        if file.version != ROADMAP_VERSION {
            return Err(corrupt(format!(
                "version {} is not supported (this build reads version {ROADMAP_VERSION})",
                file.version
            )));
        }
        if checksum_of(&file.fingerprint, file.content.get().as_bytes()) != file.checksum {
            return Err(corrupt(
                "the checksum does not match the content: the file was changed or damaged"
                    .to_string(),
            ));
        }
        if file.fingerprint != expected_fingerprint {
            return Err(PlanError::FingerprintMismatch {
                expected: expected_fingerprint.to_string(),
                found: file.fingerprint,
            });
        }
        let c: Content =
            serde_json::from_str(file.content.get()).map_err(|e| corrupt(e.to_string()))?;
        let fingerprint = file.fingerprint;
        drop(text);
        c.params.validate()?;
        // No roadmap is built with more nodes than a roadmap may ask for: a file with more
        // (17.6 million) is refused before its graph and search structures are allocated.
        // (A query's two ends may have joined the samples.)
        if c.nodes.len() > PrmParams::MAX_SAMPLES + 2 {
            return Err(corrupt(format!(
                "{} nodes, more than a roadmap may have (PrmParams::MAX_SAMPLES samples and a query's two ends)",
                c.nodes.len()
            )));
        }
        let space = JointSpace::new(
            c.joints
                .iter()
                .map(|j| match *j {
                    Joint::Wrapping => JointKind::Wrapping,
                    Joint::Limited { lo, hi } => JointKind::Limited { lo, hi },
                })
                .collect(),
        );
        let d = space.dim();
        if d == 0 {
            return Err(corrupt("no joints".to_string()));
        }
        let mut graph = UnGraph::<Node, Edge>::with_capacity(c.nodes.len(), c.edges.len());
        for (i, q) in c.nodes.into_iter().enumerate() {
            if !space.contains(&q) {
                return Err(corrupt(format!(
                    "node {i} is not a configuration of the space"
                )));
            }
            graph.add_node(Node { q });
        }
        let n = graph.node_count();
        for &(a, b, checked) in &c.edges {
            let (a, b) = (a as usize, b as usize);
            if a >= n || b >= n || a == b {
                return Err(corrupt(format!("edge ({a}, {b}) does not join two nodes")));
            }
            let cost = space.distance(&graph[NodeIndex::new(a)].q, &graph[NodeIndex::new(b)].q);
            graph.add_edge(NodeIndex::new(a), NodeIndex::new(b), Edge { cost, checked });
        }
        let mut r = Roadmap::assemble(graph, c.params, space, None);
        if r.components != c.components {
            return Err(corrupt(
                "the stored components do not match the edges".to_string(),
            ));
        }
        r.fingerprint = fingerprint;
        r.untrusted = true;
        r.draws = c.draws;
        r.build_checks = c.build_checks;
        Ok(r)
    }
}
