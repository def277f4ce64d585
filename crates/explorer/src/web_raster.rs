//! The roadmap's picture drawn in a web worker: the browser build's counterpart of the
//! desktop's raster thread ([`crate::background::roadmap_job`]).
//!
//! A page has one thread, and drawing the picture of a 700 000-edge roadmap on it (in slices
//! between frames, as `crate::sliced::roadmap_job` does) still held frames of 117–150 ms and
//! took over a minute on a loaded machine. So the page keeps the roadmap's drawing as the
//! planning worker sent it ([`Drawing`]: the node coordinates and edge indices as typed
//! arrays, never copied into the page's memory nor walked), and a second worker of the same
//! module (`web/worker.js`, the *raster worker*) draws the picture from a copy of them:
//! [`crate::raster::roadmap_image`], the desktop's own function, so the picture is the
//! desktop's to the bit ([`raster_flat`]). The worker sends the pixels back in a buffer that
//! is transferred, not copied; the page turns them into an image ([`image_of_pixels`]) and
//! uploads the texture, nothing else. A picture no longer wanted (the axes or the plan
//! changed) is dropped by terminating the raster worker, so a stale raster never delays the
//! next one.
//!
//! The wire parts build and are tested on every target.

use crate::raster::roadmap_image;
use cspace_arm::JointKind;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A flat array an outcome is read from a piece at a time: a `Vec` (the tests), or in the
/// browser a typed array transferred from the worker.
pub(crate) trait Flat<T> {
    /// Its length.
    fn len(&self) -> usize;
    /// Copies `out.len()` elements from `from` on into `out` (within the length).
    fn copy_into(&self, from: usize, out: &mut [T]);
}

impl<T: Copy> Flat<T> for Vec<T> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn copy_into(&self, from: usize, out: &mut [T]) {
        out.copy_from_slice(&self[from..from + out.len()]);
    }
}

impl<T: Copy> Flat<T> for Arc<Vec<T>> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn copy_into(&self, from: usize, out: &mut [T]) {
        out.copy_from_slice(&self[from..from + out.len()]);
    }
}

/// What picture to draw, as it crosses to the raster worker (JSON): the axis joints, their
/// kinds (`None` wraps, `Some([lo, hi])` is limited), the picture's side and the coordinates
/// per node of the flat node array.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RasterSpec {
    joints: [usize; 2],
    limits: [Option<[f64; 2]>; 2],
    side: usize,
    dim: usize,
}

impl RasterSpec {
    /// The picture of joints `joints` (of kinds `kinds`) at `side` pixels, from nodes of `dim`
    /// coordinates.
    #[cfg_attr(not(all(target_arch = "wasm32", feature = "web")), allow(dead_code))]
    pub(crate) fn new(kinds: [JointKind; 2], joints: [usize; 2], side: usize, dim: usize) -> Self {
        let limit = |k: JointKind| match k {
            JointKind::Wrapping => None,
            JointKind::Limited { lo, hi } => Some([lo, hi]),
        };
        Self {
            joints,
            limits: kinds.map(limit),
            side,
            dim,
        }
    }

    fn kinds(&self) -> [JointKind; 2] {
        self.limits.map(|l| match l {
            None => JointKind::Wrapping,
            Some([lo, hi]) => JointKind::Limited { lo, hi },
        })
    }

    /// The picture's side as [`crate::raster::roadmap_image`] draws it (2 at least).
    fn drawn_side(&self) -> usize {
        self.side.max(2)
    }
}

/// What the raster worker does: the picture of the roadmap of flat node coordinates `nodes`
/// (`spec.dim` per node) and edges `edges` (node index pairs), drawn by
/// [`crate::raster::roadmap_image`], as premultiplied RGBA bytes, row by row (the bytes of
/// its `Color32`s). `Err` says what of the arrays does not read.
pub(crate) fn raster_flat(
    spec: &RasterSpec,
    nodes: &[f64],
    edges: &[u32],
) -> Result<Vec<u8>, String> {
    if spec.dim == 0 && !nodes.is_empty() {
        return Err("node coordinates without a dimension".into());
    }
    if spec.dim > 0 && !nodes.len().is_multiple_of(spec.dim) {
        return Err(format!(
            "{} node coordinates are no whole nodes of {}",
            nodes.len(),
            spec.dim
        ));
    }
    if !edges.len().is_multiple_of(2) {
        return Err(format!("{} edge indices are no whole edges", edges.len()));
    }
    if spec.side > 4096 {
        return Err(format!(
            "a roadmap picture of side {} (at most 4096)",
            spec.side
        ));
    }
    let nodes: Vec<&[f64]> = match spec.dim {
        0 => Vec::new(),
        d => nodes.chunks_exact(d).collect(),
    };
    let edges: Vec<(usize, usize)> = edges
        .chunks_exact(2)
        .map(|e| (e[0] as usize, e[1] as usize))
        .collect();
    let image = roadmap_image(spec.kinds(), spec.joints, &nodes, &edges, spec.side);
    Ok(image.pixels.iter().flat_map(|c| c.to_array()).collect())
}

/// The page's image of the raster worker's `pixels` for `spec` (see [`raster_flat`]).
pub(crate) fn image_of_pixels(
    spec: &RasterSpec,
    pixels: &[u8],
) -> Result<egui::ColorImage, String> {
    let side = spec.drawn_side();
    if pixels.len() != side * side * 4 {
        return Err(format!(
            "a roadmap picture of {} bytes, not {side}×{side}×4",
            pixels.len()
        ));
    }
    Ok(egui::ColorImage::from_rgba_premultiplied(
        [side, side],
        pixels,
    ))
}

/// The roadmap's drawing as the planning worker sent it: its node coordinates (`dim` per
/// node) and edges (node index pairs) in flat arrays, typed arrays in the browser, held as
/// they came (the raster worker draws from a copy; nothing on the page walks them).
#[derive(Clone, Debug)]
pub struct Drawing {
    pub(crate) dim: usize,
    pub(crate) nodes: NodeArray,
    pub(crate) edges: EdgeArray,
}

/// The flat node coordinates of a [`Drawing`]: a typed array in the browser.
#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) type NodeArray = js_sys::Float64Array;
/// The flat edge indices of a [`Drawing`]: a typed array in the browser.
#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) type EdgeArray = js_sys::Uint32Array;
/// The flat node coordinates of a [`Drawing`] (the tests' stand-in for the typed array).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
pub(crate) type NodeArray = std::sync::Arc<Vec<f64>>;
/// The flat edge indices of a [`Drawing`] (the tests' stand-in for the typed array).
#[cfg(not(all(target_arch = "wasm32", feature = "web")))]
pub(crate) type EdgeArray = std::sync::Arc<Vec<u32>>;

impl Drawing {
    /// Its node count.
    pub fn node_count(&self) -> usize {
        match self.dim {
            0 => 0,
            d => Flat::len(&self.nodes) / d,
        }
    }

    /// Its edge count.
    pub fn edge_count(&self) -> usize {
        Flat::len(&self.edges) / 2
    }
}

#[cfg(all(target_arch = "wasm32", feature = "web"))]
pub(crate) use browser::RasterJob;

/// The raster worker on both sides: the page's [`RasterJob`] and the worker's
/// [`raster_in_worker`].
#[cfg(all(target_arch = "wasm32", feature = "web"))]
mod browser {
    use super::{Drawing, RasterSpec, image_of_pixels, raster_flat};
    use crate::browser::field;
    use js_sys::Uint8Array;
    use std::cell::{Cell, RefCell};
    use std::rc::Rc;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    /// What the raster worker sent about the current picture: its pixels, or why there are
    /// none.
    type Reply = Rc<RefCell<Option<Result<Uint8Array, String>>>>;

    thread_local! {
        /// The raster worker (started with the first picture, terminated when a picture in
        /// progress is no longer wanted).
        static WORKER: RefCell<Option<web_sys::Worker>> = const { RefCell::new(None) };
        /// The picture in progress: `(id, its reply)`.
        static CURRENT: RefCell<Option<(u32, Reply)>> = const { RefCell::new(None) };
        static NEXT_ID: Cell<u32> = const { Cell::new(0) };
    }

    /// The raster worker's messages: `{id, pixels}` or `{id, error}`.
    fn on_message(event: web_sys::MessageEvent) {
        let data = event.data();
        let Some(reply) = crate::browser::current_job(&CURRENT, &data) else {
            return;
        };
        let got = match field(&data, "pixels").dyn_into::<Uint8Array>() {
            Ok(pixels) => Ok(pixels),
            Err(_) => Err(field(&data, "error")
                .as_string()
                .unwrap_or_else(|| "the raster worker sent no pixels".into())),
        };
        *reply.borrow_mut() = Some(got);
        crate::browser::request_repaint();
    }

    /// A raster worker that died: the current picture fails with its message.
    fn on_error(event: web_sys::ErrorEvent) {
        crate::browser::worker_failed(&event, "raster", &CURRENT, &WORKER, |reply, message| {
            *reply.borrow_mut() = Some(Err(message));
        });
    }

    fn stop_worker() {
        crate::browser::stop_worker_in(&WORKER);
    }

    /// The worker, started when there is none ([`crate::browser::worker_in`]).
    fn worker() -> Result<web_sys::Worker, JsValue> {
        crate::browser::worker_in(&WORKER, on_message, on_error)
    }

    /// A roadmap picture drawn in the raster worker, with the `poll` of the desktop's
    /// [`crate::background::Job`].
    pub(crate) struct RasterJob {
        spec: RasterSpec,
        reply: Reply,
        done: Cell<bool>,
    }

    impl std::fmt::Debug for RasterJob {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.debug_struct("RasterJob")
                .field("spec", &self.spec)
                .finish_non_exhaustive()
        }
    }

    impl RasterJob {
        /// Sends `drawing` (a copy of its arrays: the page keeps them) to the raster worker
        /// to be drawn as `spec` says.
        pub(crate) fn spawn(spec: RasterSpec, drawing: &Drawing) -> Self {
            let reply: Reply = Rc::new(RefCell::new(None));
            let id = NEXT_ID.with(|n| {
                n.set(n.get().wrapping_add(1));
                n.get()
            });
            CURRENT.with(|c| *c.borrow_mut() = Some((id, reply.clone())));
            let sent = serde_json::to_string(&spec)
                .map_err(|e| e.to_string())
                .and_then(|text| {
                    let message = js_sys::Object::new();
                    let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&message, &k.into(), v);
                    set("id", &id.into())
                        .and_then(|_| set("raster", &text.into()))
                        .and_then(|_| set("nodes", &drawing.nodes))
                        .and_then(|_| set("edges", &drawing.edges))
                        .and_then(|_| worker())
                        // Structured clone: the page's arrays stay with the page (a memory
                        // copy in the browser, no walk through the edges).
                        .and_then(|w| w.post_message(&message))
                        .map_err(|e| format!("{e:?}"))
                });
            if let Err(e) = sent {
                *reply.borrow_mut() = Some(Err(format!("the raster worker could not start: {e}")));
            }
            Self {
                spec,
                reply,
                done: Cell::new(false),
            }
        }

        /// The picture once the worker sent it (`Some(None)` when collected already or when
        /// it could not be drawn: the roadmap is not shown then, and the console says why).
        pub(crate) fn poll(&self) -> Option<Option<egui::ColorImage>> {
            if self.done.get() {
                return Some(None);
            }
            let got = self.reply.borrow_mut().take()?;
            self.done.set(true);
            let image = got.and_then(|pixels| image_of_pixels(&self.spec, &pixels.to_vec()));
            match image {
                Ok(image) => Some(Some(image)),
                Err(e) => {
                    web_sys::console::warn_1(&format!("the roadmap is not shown: {e}").into());
                    Some(None)
                }
            }
        }
    }

    impl Drop for RasterJob {
        /// A picture still being drawn is no longer wanted: its worker is terminated (the
        /// next picture starts a fresh one), so it does not hold up the next.
        fn drop(&mut self) {
            if self.done.get() {
                return;
            }
            let current = CURRENT.with(|c| {
                c.borrow()
                    .as_ref()
                    .is_some_and(|(_, r)| Rc::ptr_eq(r, &self.reply))
            });
            if current {
                CURRENT.with(|c| *c.borrow_mut() = None);
                stop_worker();
            }
        }
    }

    /// In the raster worker (`web/worker.js`): the roadmap picture `spec` (JSON, see
    /// [`RasterSpec`]) of flat node coordinates `nodes` and edge indices `edges`, as
    /// premultiplied RGBA bytes (see [`raster_flat`]).
    #[wasm_bindgen]
    pub fn raster_in_worker(spec: &str, nodes: &[f64], edges: &[u32]) -> Result<Vec<u8>, JsValue> {
        let spec: RasterSpec =
            serde_json::from_str(spec).map_err(|e| JsValue::from_str(&e.to_string()))?;
        raster_flat(&spec, nodes, edges).map_err(|e| JsValue::from_str(&e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The raster worker's picture (the spec across the wire as JSON, the flat arrays, the
    /// pixels back into an image) is the desktop's `roadmap_image` to the last bit, on
    /// wrapping and on limited axes, for 2- and 3-joint nodes on any two axes.
    #[test]
    fn the_worker_draws_the_desktop_picture() {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let tau = std::f64::consts::TAU;
        let n = 5000;
        let mut nodes: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                (0..3)
                    .map(|_| (next() % 1_000_000) as f64 / 1e6 * tau)
                    .collect()
            })
            .collect();
        nodes[7][1] = f64::NAN;
        let edges: Vec<(usize, usize)> = (0..4 * n)
            .map(|_| ((next() % n as u64) as usize, (next() % n as u64) as usize))
            .collect();
        let flat_nodes: Vec<f64> = nodes.iter().flatten().copied().collect();
        let flat_edges: Vec<u32> = edges
            .iter()
            .flat_map(|&(a, b)| [a as u32, b as u32])
            .collect();
        let limited = JointKind::Limited { lo: 0.5, hi: 5.0 };
        for (kinds, joints, side) in [
            ([JointKind::Wrapping; 2], [0, 1], 512),
            ([JointKind::Wrapping, limited], [2, 0], 256),
            ([limited, limited], [1, 2], 300),
        ] {
            let whole = roadmap_image(kinds, joints, &nodes, &edges, side);
            let spec = RasterSpec::new(kinds, joints, side, 3);
            let text = serde_json::to_string(&spec).expect("out");
            let back: RasterSpec = serde_json::from_str(&text).expect("in");
            assert_eq!(back, spec);
            let pixels = raster_flat(&back, &flat_nodes, &flat_edges).expect("drawn");
            let image = image_of_pixels(&back, &pixels).expect("an image");
            assert_eq!(image.size, whole.size);
            assert!(
                image.pixels == whole.pixels,
                "{joints:?}: the worker's picture differs"
            );
            assert!(whole.pixels.iter().any(|p| p.a() > 0), "a blank picture");
        }
    }

    /// Arrays that are no whole nodes or edges, and pixels of another size, are refused, not
    /// drawn wrong.
    #[test]
    fn bad_arrays_are_refused() {
        let spec = RasterSpec::new([JointKind::Wrapping; 2], [0, 1], 256, 2);
        let e = raster_flat(&spec, &[0.0, 1.0, 2.0], &[]).expect_err("refused");
        assert!(e.contains("no whole nodes"), "{e}");
        let e = raster_flat(&spec, &[0.0, 1.0], &[0]).expect_err("refused");
        assert!(e.contains("no whole edges"), "{e}");
        let e = image_of_pixels(&spec, &[0; 16]).expect_err("refused");
        assert!(e.contains("256×256×4"), "{e}");
        // Edges to nodes that are not there are skipped, as on the desktop.
        let pixels = raster_flat(&spec, &[1.0, 1.0], &[0, 9]).expect("drawn");
        assert_eq!(pixels.len(), 256 * 256 * 4);
    }
}
