-- wrk script: each request submits a different prepared trial (POST /api/trials) with the
-- cookie of the participant it was started for. Arguments after `--`: FIRST COUNT THREADS
-- [PAUSE_MS] (the prepared trials FIRST .. FIRST+COUNT-1, split across THREADS wrk threads;
-- each connection waits PAUSE_MS between its answer and its next submission, a client that
-- paces itself, instead of sending as fast as the server answers).
-- The trial ids and participants follow bench/server-load.sh's fill: trial n has the id
-- 00000000-0000-4000-8000-<n, 12 digits> and belongs to participant n % 1000.

local threads = 0

function setup(thread)
  thread:set("thread_index", threads)
  threads = threads + 1
end

function init(args)
  first = tonumber(args[1])
  count = tonumber(args[2])
  stride = tonumber(args[3])
  pause = tonumber(args[4] or "0")
  sent = 0
end

function delay()
  return pause
end

local function uuid(prefix, n)
  return string.format("%s-%012d", prefix, n)
end

function request()
  local i = thread_index + sent * stride
  sent = sent + 1
  if i >= count then
    -- Out of prepared trials: stop this thread (the run's duration is the cap otherwise).
    wrk.thread:stop()
    i = count - 1
  end
  local n = first + i
  local body = string.format(
    '{"trial_id":"%s","record":{"game":"robot-positioning","variant":"original","parameter":1,' ..
    '"seed":%d,"input":[{"n":30,"k":1}],"outcome":"abandoned","completion_ticks":30}}',
    uuid("00000000-0000-4000-8000", n), n)
  local headers = {
    ["Content-Type"] = "application/json",
    ["Cookie"] = "participant=" .. uuid("00000000-0000-4000-9000", n % 1000),
  }
  return wrk.format("POST", "/api/trials", headers, body)
end
