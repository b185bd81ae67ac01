// Entry point of the play page: loads the wasm client and starts a trial on the canvas.
// Everything else (server calls, simulation, drawing, keyboard, saving) happens in Rust.

import { boot } from "./boot.js";

boot({
  noun: "game",
  start: (client, canvas) => client.start_play(canvas),
  failed: (message) => `${message}. Reload the page to try again.`,
});
