"""The test programs a `cargo test --no-run --message-format=json` built, one path a line.

    cargo test … --no-run -q --message-format=json | python3 scripts/lib/test_programs.py DIR [--except NAME …]

Only those of the package in the workspace folder DIR (`server`, `tests`), and none of the
targets named after --except. scripts/test runs them itself: the server's again on
PostgreSQL, the wasm32 ones two at a time.
"""

import json
import sys


def main(argv):
    if not argv or argv[0].startswith("-"):
        sys.exit("usage: test_programs.py DIR [--except NAME …]")
    folder, rest = argv[0], argv[1:]
    excepted = set(rest[1:]) if rest[:1] == ["--except"] else set()
    if rest and rest[0] != "--except":
        sys.exit(f"unknown argument {rest[0]!r}")
    for line in sys.stdin:
        m = json.loads(line)
        if (
            m.get("reason") == "compiler-artifact"
            and m.get("executable")
            and m["profile"]["test"]
            and m["package_id"].split("#")[0].endswith("/" + folder)
            and m["target"]["name"] not in excepted
        ):
            print(m["executable"])


if __name__ == "__main__":
    main(sys.argv[1:])
