// Entry point of /trials/{id}/replay: loads the wasm client (/watch's bundle, which has the
// automatic controller for the race) and plays the page's trial back on the canvas.
// Everything else (the replay, the controls, the overlays) happens in Rust.

import { boot } from "./boot.js";

boot({
  noun: "replay",
  start: (client, canvas) => client.start_replay(canvas),
  failed: (message) => `${message}.`,
});
