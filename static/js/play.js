// Entry point of the play page: asks for the trial and loads the wasm client side by side,
// then starts the trial on the canvas. Everything else (simulation, drawing, keyboard,
// saving) happens in Rust.

import { boot } from "./boot.js";
import { keepEarlyKeys } from "./early-keys.js";
import { requestTrial } from "./trial-start.js";

const trial = requestTrial(document.getElementById("game-canvas"));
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
