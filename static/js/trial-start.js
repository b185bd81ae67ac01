// Asks the server for the play page's trial at once, while the wasm module downloads, so
// the first frame does not wait one more round trip after it (issue 22). The client takes
// the answer over (`start_play`, client/src/api.rs `started_trial`) and words every failure.
// The promise never rejects (a failure nobody awaits yet would be an unhandled rejection):
// it resolves to the answer's status and body, or to the reason there was none.

const START_URL = "/api/trials/start";

// The trial's start scene as the server draws it (/preview/GAME?parameter=…&seed=…), behind
// the blank field while the module downloads: the player sees the level they were given at
// once, and the client's first picture, which is opaque, covers it.
function showStartScene(canvas, answer) {
  if (answer.status !== 201) return;
  let trial;
  try {
    trial = JSON.parse(answer.body);
  } catch {
    return; // the client reports an answer it cannot read
  }
  const query = new URLSearchParams({ parameter: String(trial.parameter), seed: String(trial.seed) });
  if (trial.variant) query.set("variant", trial.variant);
  canvas.style.backgroundImage = `url("/preview/${encodeURIComponent(trial.game)}?${query}")`;
  canvas.style.backgroundSize = "100% 100%";
}

// null on the sandbox page (its trial is the page's own, no server call) or without a canvas.
export function requestTrial(canvas) {
  if (!canvas || canvas.hasAttribute("data-sandbox")) return null;
  return fetch(START_URL, {
    method: "POST",
    credentials: "same-origin",
    headers: { "Content-Type": "application/json", Accept: "application/json" },
    body: JSON.stringify({ game: canvas.dataset.game }),
  })
    .then(async (response) => ({ status: response.status, body: await response.text() }))
    .then((answer) => {
      showStartScene(canvas, answer);
      return answer;
    })
    .catch((error) => ({ error: String(error && error.message ? error.message : error) }));
}
