// Asks the server for the play page's trial at once, while the page is still arriving and
// long before the wasm module is ready, so the first frame does not wait one more round
// trip after it. A classic script, first in the play page's head and right after its
// settings (server/src/views/play.rs): a module script would run only after the whole page
// is parsed and its module graph read, 0.1–0.15 s later on a repeat visit
// (docs/performance.md, "Repeat visits"). What to ask, where, and where the start scene's
// still is drawn are the server's to say: it writes them into the page as JSON
// (`StartScript`, shared/src/trial_protocol/page.rs), so this script spells no path of the
// API. The answer is parsed here, once; play.js hands the promise (`window[PROMISE]`) to the
// client, which takes the parsed answer over (`start_play`, client/src/api.rs
// `started_trial`) and words every failure. The promise never rejects (a failure nobody
// awaits yet would be an unhandled rejection): it resolves to the answer's status and body
// (its JSON, or its text where it is none), or to the reason there was no answer.
"use strict";
(() => {
  // The settings' element: only the play page has it (the sandbox's trial is the page's own).
  const SETTINGS_ID = "trial-start-settings";
  // Where play.js finds the request: the one name this script gives the page.
  const PROMISE = "swarmControlTrialRequest";
  // The field the still is drawn behind; the answer can come before the body is parsed.
  const CANVAS_ID = "game-canvas";

  function readSettings() {
    const element = document.getElementById(SETTINGS_ID);
    return element ? JSON.parse(element.textContent) : null;
  }

  // The body's JSON, or its text where it is not JSON (an HTML error page of a proxy).
  function readBody(text) {
    try {
      return JSON.parse(text);
    } catch {
      return text;
    }
  }

  // Resolves to the canvas once the page has it (null if the page has none).
  function canvasReady() {
    const now = document.getElementById(CANVAS_ID);
    if (now || document.readyState !== "loading") return Promise.resolve(now);
    return new Promise((resolve) =>
      document.addEventListener("DOMContentLoaded", () => resolve(document.getElementById(CANVAS_ID)), { once: true }),
    );
  }

  // The trial's start scene as the server draws it (the settings' `preview`, with the
  // answer's fields they name as its query), behind the blank field while the module
  // loads: the player sees the level they were given at once, and the client's first
  // picture, which is opaque, covers it.
  function showStartScene(canvas, settings, answer) {
    const trial = answer.body;
    if (!canvas || answer.status !== 201 || !trial || typeof trial !== "object") return;
    const query = new URLSearchParams();
    for (const name of settings.preview_query) {
      const value = trial[name];
      if (value !== undefined && value !== null && value !== "") query.set(name, String(value));
    }
    canvas.style.backgroundImage = `url("${settings.preview}?${query}")`;
    canvas.style.backgroundSize = "100% 100%";
  }

  const settings = readSettings();
  if (!settings) return; // the sandbox: no server call
  window[PROMISE] = fetch(settings.url, {
    method: "POST",
    credentials: "same-origin",
    headers: { "Content-Type": "application/json", Accept: "application/json" },
    body: JSON.stringify(settings.request),
  })
    .then(async (response) => ({ status: response.status, body: readBody(await response.text()) }))
    .then(async (answer) => {
      showStartScene(await canvasReady(), settings, answer);
      return answer;
    })
    .catch((error) => ({ error: String(error && error.message ? error.message : error) }));
})();
