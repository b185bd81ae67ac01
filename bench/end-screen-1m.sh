#!/usr/bin/env bash
# Benchmark: the end screen a player sees after a game, over 1,000,000 verified trials of
# others in SQLite.
#   bench/end-screen-1m.sh [TRIALS]     (default 1000000; needs the sqlite3 CLI)
#   BIN=path/to/swarmcontrol bench/end-screen-1m.sh   (another build, e.g. an older commit's)
# Builds the release server (unless BIN is given), lets it create a fresh database, fills
# it with TRIALS won "Varying number" trials of another participant (bench/lib/fill.sh, as
# bench/results-1m.sh does), then a participant of its own consents and plays one trial:
# the won fixture at N = 30 (tests/fixtures/won-varying-number-n30.json), on an assignment
# written into the database (the API draws N itself), submitted through the API and
# verified by the server. Then its end screen, `/trials/{id}/end`: the first request (which
# builds the in-memory table), 3 warm-ups, 20 timed requests with curl (median, slowest),
# and the size of the answer in bytes.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS="${1:-1000000}"
source bench/lib/filled.sh
filled_server "$TRIALS"

# The player: a participant cookie, the consent, one trial at N = 30 on a seed no filled
# trial has (they have 1..TRIALS).
curl -s -o /dev/null -c "$DIR/jar" "$URL/"
curl -s -o /dev/null -b "$DIR/jar" -c "$DIR/jar" -d 'next=/' "$URL/consent"
ME="$(awk '$6 == "participant" {print $7}' "$DIR/jar")"
TRIAL="11111111-1111-4111-8111-111111111111"
SEED=9000000000
sqlite3 -cmd '.timeout 5000' "$DB" "INSERT INTO trial_assignments (trial_id, participant_id, game, variant, parameter, seed, created_at) \
  VALUES ('$TRIAL', '$ME', 'varying-number', 'constant-total-force', '30', $SEED, '2026-12-18T00:00:00.000Z')"
RECORD="$(python3 -c "
import json, sys
r = json.load(open('tests/fixtures/won-varying-number-n30.json'))
r['seed'] = $SEED
print(json.dumps({'trial_id': '$TRIAL', 'record': r}))")"
curl -s -o /dev/null -w 'submitted: %{http_code}\n' -b "$DIR/jar" -H 'Content-Type: application/json' -d "$RECORD" "$URL/api/trials"
for _ in $(seq 300); do
  if curl -s -b "$DIR/jar" "$URL/api/trials/$TRIAL" | grep -q '"status":"verified"'; then break; fi
  sleep 0.1
done
curl -s -b "$DIR/jar" "$URL/api/trials/$TRIAL" | grep -o '"status":"[a-z]*"'

END="/trials/$TRIAL/end"
curl -s -o /dev/null -b "$DIR/jar" -w 'first end screen (the in-memory table is built at start, in the background, or by this request): %{time_total} s\n' "$URL$END"
for _ in 1 2 3; do curl -s -o /dev/null -b "$DIR/jar" "$URL$END"; done
for _ in $(seq 20); do curl -s -o /dev/null -b "$DIR/jar" -w '%{time_total}\n' "$URL$END"; done |
  sort -n | awk '{t[NR] = $1} END {printf "end screen over the trials: median %6.1f ms, slowest %6.1f ms\n", 1000 * (t[10] + t[11]) / 2, 1000 * t[NR]}'
curl -s -b "$DIR/jar" -o "$DIR/end.html" -w 'end screen size: %{size_download} bytes\n' "$URL$END"
grep -o 'You were faster than [^<]*' "$DIR/end.html" || true
