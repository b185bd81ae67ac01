// Entry point of /watch: loads the wasm client and lets the automatic controller steer the
// swarm on the canvas. Everything else (the world, the controller, the overlays, the keys
// and buttons, storing the run) happens in Rust.

import { boot } from "./boot.js";

boot({
  noun: "simulation",
  start: (client, canvas) => client.start_watch(canvas),
  failed: (message) => `${message}.`,
});
