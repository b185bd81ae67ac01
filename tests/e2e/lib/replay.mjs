// The replay page's browser checks (tests/e2e/site.mjs runs them): a trial's replay reaches
// its end at the stored tick with the server's final-state hash, the scrub bar seeks to a
// tick whose state equals a fresh replay's to that tick, the views switch, the automatic
// controller races beside an AI trial, a rejected trial is its sender's alone, and on a
// phone the field, the scrub bar and the controls are in view together.
import { check, state } from './harness.mjs';

/** Opens `url` (a replay page) and waits for its client to run. */
export async function openReplay(page, url) {
  const response = await page.goto(url);
  check(response.ok(), `expected ${url} to answer 200, got ${response.status()}`);
  try {
    await page.waitForFunction(() => window.swarmControl && window.swarmControl.state().last_tick !== undefined, null, {
      timeout: 30000,
      polling: 50,
    });
  } catch {
    throw new Error(`expected the replay to start at ${url}; #game-status says: ${await page.locator('#game-status').innerText()}`);
  }
  return state(page);
}

/**
 * The replay of a stored trial of `ticks` ticks and `outcome`, on a page opened with
 * `?clock=manual`: played to its end, it gives the stored outcome at the stored tick and
 * the server's final-state hash; then the scrub bar's seek, against a fresh replay; then
 * the views.
 */
export async function replayMatches(page, { ticks, end }) {
  const first = await state(page);
  check(first.tick === 0 && first.last_tick === ticks, `expected the replay at tick 0 of ${ticks}, it is at ${first.tick} of ${first.last_tick}`);
  check(first.stored_final_hash, 'expected the page to carry the server\'s final-state hash of a verified trial');
  await page.evaluate((n) => window.swarmControl.advance(n), ticks + 100);
  const done = await state(page);
  check(
    done.tick === ticks && done.end === end && done.final_hash === done.stored_final_hash && done.agrees === true,
    `expected the replay to end ${end} at tick ${ticks} with the server's hash ${done.stored_final_hash}; it ended ${done.end} at ${done.tick} with ${done.final_hash}`,
  );
  const status = await page.locator('#game-status').innerText();
  check(/same result as the server's replay, to the final state/.test(status), `expected #game-status to say the replay agrees with the server's; it says: ${status}`);

  // The scrub bar, as a viewer drags it (an input event per value), then a fresh replay of
  // as many ticks.
  const target = Math.floor(ticks * 0.6) + 7;
  const scrub = page.locator('#replay-scrub');
  await scrub.fill(String(Math.floor(ticks / 3)));
  await scrub.fill(String(target));
  // A seek goes on a frame's budget at a time (the page never stalls).
  await page.waitForFunction((t) => window.swarmControl.state().seeking === null && window.swarmControl.state().tick === t, target, { timeout: 30000 });
  const scrubbed = await state(page);
  check(scrubbed.tick === target, `expected the scrub bar to seek to tick ${target}, the replay is at ${scrubbed.tick}`);
  await page.reload();
  await page.waitForFunction(() => window.swarmControl && window.swarmControl.state().last_tick !== undefined, null, { timeout: 30000 });
  await page.evaluate((n) => window.swarmControl.advance(n), target);
  const fresh = await state(page);
  check(
    fresh.tick === target && fresh.state_hash === scrubbed.state_hash,
    `expected the state at tick ${target} after a seek (${scrubbed.state_hash}) to equal a fresh replay's (${fresh.state_hash} at ${fresh.tick})`,
  );

  // The keys: → and ← step a tick, Space plays and pauses.
  await page.locator('#game-canvas').focus();
  await page.keyboard.press('ArrowRight');
  check((await state(page)).tick === target + 1, 'expected → to step one tick on');
  await page.keyboard.press('ArrowLeft');
  check((await state(page)).tick === target, 'expected ← to step one tick back');
  await page.keyboard.press('Space');
  check((await state(page)).playing, 'expected Space to play');
  await page.keyboard.press('Space');
  check(!(await state(page)).playing, 'expected Space again to pause');

  for (const view of ['mean', 'convex-hull', 'mean-variance', 'full-state']) {
    await page.selectOption('#replay-view', view);
    const s = await state(page);
    check(s.view === view && s.state_hash === fresh.state_hash, `expected the view to switch to ${view} without changing the state, got ${s.view} at ${s.state_hash}`);
  }
  await page.selectOption('#replay-view', '');
  const back = await state(page);
  check(back.view === back.played_view, `expected "as played" to show the player's view ${back.played_view}, got ${back.view}`);
}

/** Race the controller: its trial on the same level and seed, delivered at `ticks`. */
export async function raceDelivers(page, ticks) {
  await page.locator('[data-replay-overlay="race"]').check();
  // Its trial is computed at once; its replay then catches up with this one's tick.
  await page.waitForFunction(() => window.swarmControl.state().race_result !== null && window.swarmControl.state().seeking === null, null, {
    timeout: 60000,
  });
  const s = await state(page);
  check(
    s.race_result.outcome === 'delivered' && s.race_result.ticks === ticks && s.race_tick === s.tick,
    `expected the race (VI+PF+OR on the same seed) to deliver at tick ${ticks} in step with the replay: ${JSON.stringify(s)}`,
  );
}

/** The field, the scrub bar and the controls on screen together. */
export async function controlsInView(page) {
  const viewport = page.viewportSize();
  const field = await page.locator('#game-canvas').boundingBox();
  const controls = await page.locator('.replay-controls').boundingBox();
  check(
    field && controls && field.y >= -1 && controls.y + controls.height <= viewport.height + 1,
    `expected the field and the replay's controls on screen together at ${viewport.width}×${viewport.height}, they span ${field && field.y.toFixed(1)}–${controls && (controls.y + controls.height).toFixed(1)} px`,
  );
}

/**
 * A trial whose record the server rejects (it claims a win its log does not give), sent by
 * `sender` (a consented visitor's page); resolves to its id once rejected.
 */
export async function rejectedTrial(sender, base) {
  const start = await sender.request.post(`${base}/api/trials/start`, { data: { game: 'varying-number' } });
  check(start.ok(), `expected a trial to start, got ${start.status()}`);
  const t = await start.json();
  const record = { game: t.game, variant: t.variant, parameter: t.parameter, seed: t.seed, input: [{ n: 120, k: 2 }], outcome: 'won', completion_ticks: 120 };
  const submitted = await sender.request.post(`${base}/api/trials`, { data: { trial_id: t.trial_id, record } });
  check(submitted.ok(), `expected the forged record to be stored (and rejected later), got ${submitted.status()}: ${await submitted.text()}`);
  for (const t0 = Date.now(); ; await new Promise((r) => setTimeout(r, 200))) {
    const trial = await (await sender.request.get(`${base}/api/trials/${t.trial_id}`)).json();
    if (trial.status === 'rejected') return t.trial_id;
    check(trial.status === 'pending' && Date.now() - t0 < 60000, `expected the forged trial to be rejected, it is ${trial.status}`);
  }
}
