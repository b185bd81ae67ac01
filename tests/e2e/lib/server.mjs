// The real server binary for the browser tests and the browser benchmarks: started on
// 127.0.0.1 with a SQLite file, no rate limits, the real-time rule's slack a century and no
// budget of replayed ticks per address (the tests play with a manual clock, minutes of
// simulated time in seconds, and submit at once, which no person does:
// `--plausibility-slack-seconds` and `--replay-ticks-per-address` are the documented flags
// for test and development servers), and stopped however this process ends.
// No playwright here, so bench/ (which has no node_modules of its own) can import it.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
export const binary = process.env.SWARMCONTROL_BIN || path.join(repo, 'target/debug/swarmcontrol');

// However this process ends, the servers it started end with it: `exit` runs on a normal
// end and on process.exit, which the signals are turned into.
const running = new Set();
let cleanupInstalled = false;
function installCleanup() {
  if (cleanupInstalled) return;
  cleanupInstalled = true;
  process.on('exit', () => {
    for (const child of running) child.kill('SIGKILL');
  });
  for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => process.exit(1));
}

/**
 * Starts `swarmcontrol serve` on 127.0.0.1:`port` (0: a free port) with the SQLite file
 * `database` (created if missing), or the store at `databaseUrl` when given, and the static
 * files of `staticDir`; `flags` go after the defaults, `env` beside this process's
 * environment. Resolves once the server prints its address, to
 * { addr, base, port, log(), stop(), kill() }: `log()` is the tail of its stderr, `stop()`
 * ends it with SIGTERM (a clean shutdown), `kill()` with SIGKILL (a crash), each awaited.
 * Rejects if it exits first or prints no address within `listenTimeoutMs`.
 */
export async function startServer({
  database,
  databaseUrl = null,
  port = 0,
  staticDir = path.join(repo, 'static'),
  flags = [],
  env = {},
  listenTimeoutMs = 60000,
}) {
  installCleanup();
  const child = spawn(
    binary,
    [
      'serve',
      '--addr', `127.0.0.1:${port}`,
      '--database-url', databaseUrl || `sqlite://${database}`,
      '--static-dir', staticDir,
      '--rate-limit-address', '0',
      '--rate-limit-participant', '0',
      '--plausibility-slack-seconds', '3155760000',
      '--replay-ticks-per-address', '0',
      ...flags,
    ],
    { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, ...env } },
  );
  running.add(child);
  child.once('exit', () => running.delete(child));
  let log = '';
  child.stderr.on('data', (d) => {
    log = (log + d).slice(-4000);
  });
  const addr = await new Promise((resolve, reject) => {
    let out = '';
    const seconds = listenTimeoutMs / 1000;
    const timer = setTimeout(() => reject(new Error(`the server printed no "listening" line within ${seconds} s:\n${log}`)), listenTimeoutMs);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/SwarmControl listening on http:\/\/([^/\s]+)\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[1]);
      }
    });
    child.on('error', (e) => reject(new Error(`cannot run ${binary}: ${e.message}`)));
    child.on('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`the server exited (${signal || code}) before listening:\n${log}`));
    });
  });
  const end = async (signal) => {
    if (child.exitCode !== null || child.signalCode !== null) return;
    const exited = new Promise((resolve) => child.once('exit', resolve));
    child.kill(signal);
    await exited;
  };
  return {
    addr,
    base: `http://${addr}`,
    port: Number(addr.split(':').pop()),
    log: () => log,
    stop: () => end('SIGTERM'),
    kill: () => end('SIGKILL'),
  };
}
