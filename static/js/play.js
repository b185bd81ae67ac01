// Entry point of the play page: loads the wasm client and starts a trial on the canvas.
// Everything else (server calls, simulation, drawing, keyboard, saving) happens in Rust;
// this file only turns loading failures into a sentence in #game-status.

const status = document.getElementById("game-status");
const canvas = document.getElementById("game-canvas");

function show(message) {
  if (status) status.textContent = message;
}

function describe(error) {
  if (error instanceof Error) return error.message;
  return String(error);
}

async function main() {
  if (!canvas) {
    show("The game could not start: this page has no game canvas.");
    return;
  }
  if (typeof WebAssembly !== "object") {
    show("This browser cannot run the game (it has no WebAssembly). Please try a current Firefox, Chrome, Safari or Edge.");
    return;
  }
  show("Loading the game…");

  // A dynamic import, so a missing or broken bundle lands in the catch below instead of
  // failing the whole module silently.
  let client;
  try {
    client = await import("/static/pkg/swarm_client.js");
    await client.default();
  } catch (error) {
    console.error("SwarmControl: loading the game failed", error);
    show(`The game could not be loaded (${describe(error)}). Please reload the page.`);
    return;
  }

  try {
    // Resolves once the overview is on screen; the trial then runs from browser callbacks.
    await client.start_play(canvas);
  } catch (error) {
    // The client has already put the reason on the canvas and in #game-status; repeat it
    // here in case the failure came before it could.
    console.error("SwarmControl: starting a trial failed", error);
    show(`${describe(error)}. Reload the page to try again.`);
  }
}

main();
