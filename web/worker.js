// The explorer's planning worker: a second instance of the page's wasm module (the page hands
// over its compiled WebAssembly.Module first), planning one request at a time so the page
// keeps drawing. Messages in: {module} once, then {id, request} (JSON); out: {id, done, total}
// progress, then the reply {id, header, nodes, edges, roadmap} (a JSON header, a Float64Array
// of node coordinates, a Uint32Array of edge indices, the roadmap file as a Uint8Array or
// null: their buffers are transferred, not copied, and the page takes them in slices) or
// {id, error}. A cancelled plan's worker is terminated by the page (see
// crates/explorer/src/web_plan.rs).
import init, { plan_in_worker } from "./cspace_explorer.js";

let ready = null;
self.onmessage = async (event) => {
  const message = event.data;
  if (message.module) {
    ready = init({ module_or_path: message.module });
    return;
  }
  const { id, request } = message;
  try {
    await ready;
    const reply = plan_in_worker(request, (done, total) => self.postMessage({ id, done, total }));
    const buffers = [reply.nodes.buffer, reply.edges.buffer];
    if (reply.roadmap) buffers.push(reply.roadmap.buffer);
    self.postMessage({ id, ...reply }, buffers);
  } catch (e) {
    self.postMessage({ id, error: String(e) });
  }
};
