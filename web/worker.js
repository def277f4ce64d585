// The explorer's workers: a second instance of the page's wasm module (the page hands over its
// compiled WebAssembly.Module first), one request at a time so the page keeps drawing. The page
// runs three of them: the planning worker, the raster worker and the export worker.
//
// Messages in: {module} once, then either
// - {id, request} (JSON): a plan. Out: {id, done, total} progress, then the reply
//   {id, header, nodes, edges, roadmap} (a JSON header, a Float64Array of node coordinates, a
//   Uint32Array of edge indices, the roadmap file as a Uint8Array or null) or {id, error};
// - {id, raster, nodes, edges} (a JSON picture spec, the drawing's arrays): the roadmap's
//   picture. Out: {id, pixels} (premultiplied RGBA bytes) or {id, error};
// - {id, export, roadmap} (a JSON export request, the plan's roadmap file as a Uint8Array or
//   null): the Export button's files. Out: {id, done, total} progress, then {id, names, files}
//   (the file names, a Blob each: a handle, its bytes not copied to the page) or {id, error}.
// The buffers sent back are transferred, not copied. A cancelled plan's worker, or a raster
// worker whose picture is no longer wanted, or a cancelled export's, is terminated by the page
// (see crates/explorer/src/web_plan.rs, web_raster.rs and web_export.rs).
import init, { export_in_worker, plan_in_worker, raster_in_worker } from "./cspace_explorer.js";

let ready = null;
self.onmessage = async (event) => {
  const message = event.data;
  if (message.module) {
    ready = init({ module_or_path: message.module });
    return;
  }
  const { id } = message;
  try {
    await ready;
    if (message.export) {
      const reply = export_in_worker(message.export, message.roadmap, (done, total) => self.postMessage({ id, done, total }));
      // Blobs made here (the copy is the worker's) cross as handles: the page copies nothing.
      const type = (name) => ({ png: "image/png", svg: "image/svg+xml" })[name.split(".").pop()] ?? "text/plain";
      const files = reply.files.map((f, i) => new Blob([f], { type: type(reply.names[i]) }));
      self.postMessage({ id, names: reply.names, files });
      return;
    }
    if (message.raster) {
      const pixels = raster_in_worker(message.raster, message.nodes, message.edges);
      self.postMessage({ id, pixels }, [pixels.buffer]);
      return;
    }
    const reply = plan_in_worker(message.request, (done, total) => self.postMessage({ id, done, total }));
    const buffers = [reply.nodes.buffer, reply.edges.buffer];
    if (reply.roadmap) buffers.push(reply.roadmap.buffer);
    self.postMessage({ id, ...reply }, buffers);
  } catch (e) {
    self.postMessage({ id, error: String(e) });
  }
};
