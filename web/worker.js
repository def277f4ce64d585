// The explorer's planning worker: a second instance of the page's wasm module (the page hands
// over its compiled WebAssembly.Module first), planning one request at a time so the page
// keeps drawing. Messages in: {module} once, then {id, request} (JSON); out: {id, done, total}
// progress, then {id, outcome} (JSON) or {id, error}. A cancelled plan's worker is terminated
// by the page (see crates/explorer/src/web_plan.rs).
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
    const outcome = plan_in_worker(request, (done, total) => self.postMessage({ id, done, total }));
    self.postMessage({ id, outcome });
  } catch (e) {
    self.postMessage({ id, error: String(e) });
  }
};
