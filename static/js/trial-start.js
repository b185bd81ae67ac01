// Asks the server for the play page's trial at once, while the wasm module downloads, so
// the first frame does not wait one more round trip after it. What to ask, where, and where
// the start scene's still is drawn are the server's to say: it writes them into the play
// page as JSON (`StartScript`, shared/src/trial_protocol/page.rs), so this script spells no
// path of the API. The answer is parsed here, once; the client takes the parsed answer
// over (`start_play`, client/src/api.rs `started_trial`) and words every failure.
// The promise never rejects (a failure nobody awaits yet would be an unhandled rejection):
// it resolves to the answer's status and body (its JSON, or its text where it is none), or
// to the reason there was no answer.

// The settings' element: only the play page has it (the sandbox's trial is the page's own).
const SETTINGS_ID = "trial-start-settings";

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

// The trial's start scene as the server draws it (the settings' `preview`, with the
// answer's fields they name as its query), behind the blank field while the module
// downloads: the player sees the level they were given at once, and the client's first
// picture, which is opaque, covers it.
function showStartScene(canvas, settings, answer) {
  const trial = answer.body;
  if (answer.status !== 201 || !trial || typeof trial !== "object") return;
  const query = new URLSearchParams();
  for (const name of settings.preview_query) {
    const value = trial[name];
    if (value !== undefined && value !== null && value !== "") query.set(name, String(value));
  }
  canvas.style.backgroundImage = `url("${settings.preview}?${query}")`;
  canvas.style.backgroundSize = "100% 100%";
}

// null on the sandbox page (no settings: no server call) or without a canvas.
export function requestTrial(canvas) {
  const settings = readSettings();
  if (!canvas || !settings) return null;
  return fetch(settings.url, {
    method: "POST",
    credentials: "same-origin",
    headers: { "Content-Type": "application/json", Accept: "application/json" },
    body: JSON.stringify(settings.request),
  })
    .then(async (response) => ({ status: response.status, body: readBody(await response.text()) }))
    .then((answer) => {
      showStartScene(canvas, settings, answer);
      return answer;
    })
    .catch((error) => ({ error: String(error && error.message ? error.message : error) }));
}
