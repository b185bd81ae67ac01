// Loads the wasm client and calls one of its entry points on the page's canvas, turning
// loading failures into a sentence in #game-status (the client shows its own errors once it
// runs). Shared by play.js (a trial) and watch.js (the automatic controller).

const status = document.getElementById("game-status");
const canvas = document.getElementById("game-canvas");

function show(message) {
  if (status) status.textContent = message;
}

function describe(error) {
  if (error instanceof Error) return error.message;
  return String(error);
}

// `start(client, canvas)` runs the page; `failed(message)` words a failure to start;
// `noun` names what is loading ("game").
export async function boot({ noun, start, failed }) {
  if (!canvas) {
    show(`The ${noun} could not start: this page has no ${noun} canvas.`);
    return;
  }
  if (typeof WebAssembly !== "object") {
    show(`This browser cannot run the ${noun} (it has no WebAssembly). Please try a current Firefox, Chrome, Safari or Edge.`);
    return;
  }
  show(`Loading the ${noun}…`);

  // A dynamic import, so a missing or broken bundle lands in the catch below instead of
  // failing the whole module silently.
  let client;
  try {
    client = await import("/static/pkg/swarm_client.js");
    await client.default();
  } catch (error) {
    console.error(`SwarmControl: loading the ${noun} failed`, error);
    show(`The ${noun} could not be loaded (${describe(error)}). Please reload the page.`);
    return;
  }

  try {
    // Resolves once the page is running; the rest runs from browser callbacks.
    await start(client, canvas);
  } catch (error) {
    // The client has already put the reason in #game-status; repeat it here in case the
    // failure came before it could.
    console.error("SwarmControl: starting failed", error);
    show(failed(describe(error)));
  }
}
