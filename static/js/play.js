// Entry point of the play page: loads the wasm client while the trial the page asked for
// (trial-start.js, first in the head) is on its way, then starts the trial on the canvas.
// Everything else (simulation, drawing, keyboard, saving) happens in Rust.

import { boot } from "./boot.js";
import { keepEarlyKeys } from "./early-keys.js";

// The sandbox asks for none (its page has no settings, so trial-start.js made no request).
const trial = window.swarmControlTrialRequest ?? null;
let steered = () => {};
const early = keepEarlyKeys(() => steered());

boot({
  noun: "game",
  // A key pressed while it loads starts the trial once it is shown; the status says so.
  onSteer: (restate) => (steered = restate),
  note: () => (early.steered ? " Your key starts it as soon as it is ready." : ""),
  start: (client, canvas) => client.start_play(canvas, trial, early),
  failed: (message) => `${message}. Reload the page to try again.`,
});
