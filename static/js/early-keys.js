// The keys pressed while the module loads: kept (every keydown and keyup, in order) and
// handed to the client, which plays them through its own key handling once it listens
// (client/src/page/keys.rs, `replay_early`), so the player's first key starts the trial
// as soon as it is shown instead of being lost. The client decides what a key does; this
// only keeps them, and tells the page when one looks like steering.

// The steering keys as the client reads them (client/src/keyboard.rs, `direction_bit`),
// here only to word the loading note.
const STEERING = new Set(["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "KeyA", "KeyD", "KeyW", "KeyS"]);

// `onSteer()` is called at the first steering key. The object returned goes to the
// client: `events`, and `stop()`, which it calls when its own listeners take over.
export function keepEarlyKeys(onSteer) {
  const kept = { events: [], steered: false };
  const keep = (e) => {
    kept.events.push(e);
    if (e.type === "keydown" && !kept.steered && STEERING.has(e.code) && !(e.ctrlKey || e.metaKey || e.altKey)) {
      kept.steered = true;
      onSteer();
    }
  };
  window.addEventListener("keydown", keep);
  window.addEventListener("keyup", keep);
  kept.stop = () => {
    window.removeEventListener("keydown", keep);
    window.removeEventListener("keyup", keep);
  };
  return kept;
}
