"""Downloads and datasets as pandas DataFrames (needs the ``pandas`` extra)."""

import io
import json
import os
import zipfile


def _parameter(v):
    """A CSV cell's parameter as the value it is: a whole number, or a name."""
    if isinstance(v, str) and v.lstrip("-").isdigit():
        return int(v)
    return v


def _log(v):
    if isinstance(v, str):  # a CSV cell; NaN (an empty one) is no log
        return json.loads(v) if v.strip() else None
    if isinstance(v, list):
        return v
    return None


def _frame_of_lines(text):
    import pandas as pd

    rows = [json.loads(line) for line in text.splitlines() if line.strip()]
    return pd.DataFrame(rows)


def read_trials(path):
    """A download (``trials.csv`` or ``trials.jsonl``, with or without input logs) or a
    dataset (``dataset.zip``: its logs, which carry every column) as a DataFrame, a row per
    trial with the download's columns (docs/data-dictionary.md). ``parameter`` holds the
    level as it is (a number, or a name such as ``"mean"``), and ``input_log``, where
    present, the parsed run-length log (a list of runs), so a row passes as it is to
    ``Experiment.replay`` or ``replay_many``."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("read_trials needs pandas: pip install './python[pandas]'") from None

    path = os.fspath(path)
    lower = path.lower()
    if lower.endswith(".zip"):
        with zipfile.ZipFile(path) as z:
            logs = sorted(n for n in z.namelist() if n.startswith("logs/") and n.endswith(".jsonl"))
            if not logs:
                raise ValueError("%s: no input logs (logs/*.jsonl): not a dataset of this site" % path)
            frames = [_frame_of_lines(z.read(n).decode("utf-8")) for n in logs]
        df = pd.concat(frames, ignore_index=True)
    elif lower.endswith(".jsonl") or lower.endswith(".json"):
        with open(path, encoding="utf-8") as f:
            df = _frame_of_lines(f.read())
    else:
        with open(path, encoding="utf-8", newline="") as f:
            # Only an empty cell is missing (a user agent may well say "null").
            df = pd.read_csv(
                io.StringIO(f.read()),
                dtype={"parameter": str, "input_log": str},
                keep_default_na=False,
                na_values=[""],
            )
    if "parameter" in df.columns:
        df["parameter"] = df["parameter"].map(_parameter).astype(object)
    if "input_log" in df.columns:
        df["input_log"] = df["input_log"].map(_log).astype(object)
    return df


def records(df):
    """The rows of a DataFrame from ``read_trials`` as dicts for ``replay_many``."""
    return [{k: v for k, v in row.items()} for row in df.to_dict(orient="records")]
