#!/usr/bin/env bash
# A person's wait for a verdict during an AI flood: the release server (BIN, or built here)
# on a fresh SQLite store with its default limits and 2 verification workers; one
# participant starts and submits FLOOD (30) AI trials of "Varying number" at 500 robots,
# each an idle log as long as the time limit (54,000 ticks: about 26 s of a core to
# replay), as fast as the server answers; then a person submits an honest abandoned trial
# (started before the flood, submitted once it could have been played) and the script
# prints how many AI trials were stored, and how long the person's verdict took.
#   bench/verifier-flood.sh                 # this checkout's server
#   BIN=/path/to/old/swarmcontrol bench/verifier-flood.sh   # another build's, e.g. main's
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib/server.sh
FLOOD="${FLOOD:-30}"
release_server
DIR="$(mktemp -d)"
DB="$DIR/flood.db"
trap 'stop_server; rm -rf "$DIR"' EXIT
start_server --verify-workers 2 "$@"
python3 - "$URL" "$FLOOD" <<'PY'
import http.cookiejar, json, sys, time, urllib.error, urllib.request

url, flood = sys.argv[1], int(sys.argv[2])

def client():
    return urllib.request.build_opener(urllib.request.HTTPCookieProcessor(http.cookiejar.CookieJar()))

def call(opener, method, path, body=None):
    request = urllib.request.Request(url + path, method=method, headers={"Origin": url,
        "Content-Type": "application/json"}, data=None if body is None else json.dumps(body).encode())
    try:
        with opener.open(request) as answer:
            return answer.status, json.loads(answer.read() or b"null")
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read() or b"null")

def record(a, ticks, outcome="abandoned"):
    return {"game": a["game"], "parameter": a["parameter"], "seed": a["seed"], "outcome": outcome,
            "completion_ticks": ticks, "input": [{"n": ticks, "k": 0}]}

person, attacker = client(), client()
status, mine = call(person, "POST", "/api/trials/start", {"game": "varying-number"})
assert status == 201, (status, mine)
began = time.monotonic()
stored, answers = 0, {}
for i in range(flood):
    status, a = call(attacker, "POST", "/api/trials/start",
                     {"game": "varying-number", "controller": "vi-pf-or", "parameter": 500, "seed": 1000 + i})
    if status != 201:
        answers[status] = answers.get(status, 0) + 1
        continue
    status, _ = call(attacker, "POST", "/api/trials", {"trial_id": a["trial_id"], "record": record(a, 54000)})
    answers[status] = answers.get(status, 0) + 1
    stored += status == 201
# The person's idle trial is 600 ticks (10 s, into the pause): submitted once it could be played.
time.sleep(max(0.0, 11.0 - (time.monotonic() - began)))
status, receipt = call(person, "POST", "/api/trials", {"trial_id": mine["trial_id"], "record": record(mine, 600)})
assert status == 201, (status, receipt)
submitted = time.monotonic()
while True:
    status, view = call(person, "GET", f"/api/trials/{mine['trial_id']}")
    if status == 200 and view.get("status") != "pending":
        break
    if time.monotonic() - submitted > 900:
        view = {"status": "still pending after 900 s"}
        break
    time.sleep(0.5)  # within the participant's rate limit (120 requests a minute)
print(f"AI trials: {flood} sent, answers {answers}, {stored} stored")
print(f"the person's verdict ({view['status']}) came {time.monotonic() - submitted:.1f} s after its submission")
PY
