// Entry point of the play page: asks for the trial and loads the wasm client side by side,
// then starts the trial on the canvas. Everything else (simulation, drawing, keyboard,
// saving) happens in Rust.

import { boot } from "./boot.js";
import { requestTrial } from "./trial-start.js";

const trial = requestTrial(document.getElementById("game-canvas"));

boot({
  noun: "game",
  start: (client, canvas) => client.start_play(canvas, trial),
  failed: (message) => `${message}. Reload the page to try again.`,
});
