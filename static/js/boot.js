// Loads the wasm client and calls one of its entry points on the page's canvas: shows the
// download's progress (load-progress.js), and turns loading failures into a sentence in
// #game-status (the client shows its own errors once it runs). Shared by play.js (a trial)
// and watch.js (the automatic controller).

import { fetchWasm, progressIndicator } from "./load-progress.js";

const status = document.getElementById("game-status");
const canvas = document.getElementById("game-canvas");

function show(message) {
  if (status) status.textContent = message;
}

// The loading messages, with the page's note after them (`note()`), and the last one said
// so that a change of the note can say it again.
let loading = "";
let noteOf = () => "";
function sayLoading(message) {
  loading = message;
  show(message + noteOf());
}

function describe(error) {
  if (error instanceof Error) return error.message;
  return String(error);
}

const TRY_ANOTHER = "Please try a current Firefox, Chrome, Safari or Edge.";

// No WebAssembly at all: an old browser, or one where it is switched off (a security
// setting, an enterprise policy, iOS Lockdown Mode).
function hasWebAssembly() {
  return typeof WebAssembly === "object" && typeof WebAssembly.instantiate === "function";
}

// The browser has WebAssembly but not what this build needs (e.g. SIMD, Safari before
// 16.4), or refused to compile or link it.
function isWasmRefusal(error) {
  return (
    hasWebAssembly() &&
    (error instanceof WebAssembly.CompileError ||
      error instanceof WebAssembly.LinkError ||
      error instanceof WebAssembly.RuntimeError)
  );
}

// Which bundle the page runs (the play pages' static/pkg, /watch's static/watch-pkg) is
// the server's to say: its head preloads the module and its glue (server/src/views/layout.rs),
// and these are the files loaded here.
function preloaded(id) {
  const link = document.getElementById(id);
  if (!link) throw new Error(`this page does not name its ${id}`);
  return link.href;
}

// `start(client, canvas)` runs the page; `failed(message)` words a failure to start;
// `noun` names what is loading ("game"); `note()`, if given, is said after each loading
// message, and `onSteer(restate)` hands over the call that says the message again with it.
export async function boot({ noun, start, failed, note, onSteer }) {
  if (note) noteOf = note;
  if (onSteer) onSteer(() => loading && sayLoading(loading));
  if (!canvas) {
    show(`The ${noun} could not start: this page has no ${noun} canvas.`);
    return;
  }
  if (!hasWebAssembly()) {
    show(
      `This browser cannot run the ${noun}: it has no WebAssembly, or it is switched off ` +
        `(some security settings and iOS Lockdown Mode turn it off). ${TRY_ANOTHER}`,
    );
    return;
  }
  sayLoading(`Loading the ${noun}…`);
  const progress = progressIndicator(canvas, noun);

  // A dynamic import, so a missing or broken bundle lands in the catch below instead of
  // failing the whole module silently.
  let client;
  try {
    client = await import(preloaded("client-glue"));
    // Compiling overlaps the download (streaming); after the last byte the bar says
    // "Starting…" for the rest of compiling and the start-up.
    const wasm = await fetchWasm(preloaded("client-module"), progress.downloaded, () => {
      progress.starting();
      sayLoading(`Starting the ${noun}…`);
    });
    await client.default({ module_or_path: wasm });
    // For bench/page-weight.mjs's timeline: when the module was ready to start.
    performance.mark("swarmcontrol:module-ready");
  } catch (error) {
    progress.remove();
    console.error(`SwarmControl: loading the ${noun} failed`, error);
    if (isWasmRefusal(error)) {
      show(`This browser cannot run the ${noun}: its WebAssembly refused the game's code (${describe(error)}). ${TRY_ANOTHER}`);
    } else {
      show(`The ${noun} could not be loaded (${describe(error)}). Please reload the page.`);
    }
    return;
  }
  progress.remove();
  loading = "";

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
