"""The test programs a `cargo test --no-run --message-format=json` built, one path a line.

    cargo test … --no-run -q --message-format=json | python3 scripts/lib/test_programs.py DIR [--except NAME …]

Only those of the package in the workspace folder DIR (`server`, `tests`), and none of the
targets named after --except. scripts/test runs them itself: the server's again on
PostgreSQL, the wasm32 ones two at a time.
"""

import argparse
import json
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", help="the package's workspace folder: server, tests")
    parser.add_argument("--except", dest="excepted", nargs="+", default=[], metavar="NAME")
    args = parser.parse_args()
    for line in sys.stdin:
        m = json.loads(line)
        if (
            m.get("reason") == "compiler-artifact"
            and m.get("executable")
            and m["profile"]["test"]
            and m["package_id"].split("#")[0].endswith("/" + args.folder)
            and m["target"]["name"] not in args.excepted
        ):
            print(m["executable"])


if __name__ == "__main__":
    main()
