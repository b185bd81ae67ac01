"""The real server for the tests, as the Rust tests start it (server/tests/common): the
built binary on 127.0.0.1 with a port it picks and prints, a temporary SQLite file, the
limits that would slow a test off, and a browser-like client with its cookies."""

import http.cookiejar
import json
import subprocess
import tempfile
import time
import urllib.error
import urllib.request

LIMITS_OFF = [
    "--rate-limit-address", "0",
    "--rate-limit-participant", "0",
    "--pending-per-participant", "0",
    "--pending-per-address", "0",
    "--replay-ticks-per-address", "0",
    "--plausibility-slack-seconds", "3155760000",
    "--completion-min-control-seconds", "0",
]


class Server:
    def __init__(self, binary, cwd, experiments=None):
        self.binary = binary
        self.dir = tempfile.TemporaryDirectory()
        args = [binary, "serve", "--addr", "127.0.0.1:0", "--database-url", "sqlite://%s/t.db" % self.dir.name]
        if experiments is not None:
            args += ["--experiments", str(experiments)]
        env = {"RUST_LOG": "warn", "PATH": "/usr/bin:/bin"}
        self.proc = subprocess.Popen(
            args + LIMITS_OFF, stdout=subprocess.PIPE, stdin=subprocess.DEVNULL, env=env, cwd=cwd, text=True
        )
        line = self.proc.stdout.readline()
        prefix = "SwarmControl listening on http://"
        if not line.startswith(prefix):
            self.proc.kill()
            raise RuntimeError("the server did not start: %r" % line)
        self.base = "http://" + line[len(prefix):].strip().rstrip("/")

    def stop(self):
        self.proc.kill()
        self.proc.wait()
        self.dir.cleanup()


class Browser:
    """Keeps cookies (the participant's), sends JSON, reads JSON whatever the status."""

    def __init__(self, server):
        self.base = server.base
        self.opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(http.cookiejar.CookieJar()))

    def request(self, method, path, body=None, form=None):
        headers, data = {}, None
        if body is not None:
            headers["Content-Type"] = "application/json"
            data = json.dumps(body).encode()
        if form is not None:
            headers["Content-Type"] = "application/x-www-form-urlencoded"
            data = form.encode()
        req = urllib.request.Request(self.base + path, data=data, method=method, headers=headers)
        try:
            with self.opener.open(req) as r:
                return r.status, r.read().decode()
        except urllib.error.HTTPError as e:
            return e.code, e.read().decode()

    def consent(self):
        # The answer is a 303 to `next`, which the opener follows to the landing page.
        status, _ = self.request("POST", "/consent", form="next=%2F")
        assert status == 200, status

    def post_json(self, path, body):
        status, text = self.request("POST", path, body=body)
        return status, json.loads(text)

    def await_verdict(self, trial_id, within=30):
        started = time.time()
        while True:
            status, text = self.request("GET", "/api/trials/%s/status" % trial_id)
            view = json.loads(text)
            if view["status"] != "pending":
                return view
            assert time.time() - started < within, view
            time.sleep(0.05)
