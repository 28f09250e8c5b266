#!/usr/bin/env python3
"""Batch: a whole log through softdob.Estimator.run, writing what softdob_estimate writes
(estimate.csv, events.csv, covariance.json) from the same flags, so that the two can be
compared file by file:

  PYTHONPATH=build/python python3 examples/python/batch.py --model=M.yaml --log=LOG.csv \
      --out=DIR [any softdob_estimate flag ...]
  cmp DIR/estimate.csv CLI_DIR/estimate.csv

Exit 2 on bad input (the CLI's message).
"""
import os
import sys

import softdob


def parse_flags(args):
    """--name=value pairs as softdob_estimate takes them: true/false as bools, numbers as
    numbers (an int where it reads as one), the rest as text."""
    flags = {}
    for a in args:
        if not a.startswith("--") or "=" not in a:
            raise ValueError(f"expected --name=value, got '{a}'")
        name, value = a[2:].split("=", 1)
        if value in ("true", "false"):
            flags[name] = value == "true"
            continue
        for kind in (int, float):
            try:
                flags[name] = kind(value)
                break
            except ValueError:
                pass
        else:
            flags[name] = value
    for required in ("model", "log"):
        if required not in flags:
            raise ValueError(f"--{required}: required")
    return flags


def main(argv):
    flags = parse_flags(argv[1:])
    model = softdob.Model.load(flags.pop("model"))
    log = softdob.read_log(model, flags.pop("log"), max_gap=flags.get("max_gap", 1.0))
    out = flags.pop("out", "out/python_batch")
    est = softdob.Estimator(model, **flags)
    result = est.run(log["t"], log["q"], log["u"])
    os.makedirs(out, exist_ok=True)
    softdob.write_csv(os.path.join(out, "estimate.csv"), result["columns"], result["table"])
    written = ["estimate.csv"]
    if est.has_detection:
        events = est.events()
        softdob.write_csv(os.path.join(out, "events.csv"), events["columns"], events["table"])
        written.append(f"events.csv ({events['table'].shape[0]} events)")
    if est.covariance_json is not None and "calibration_log" in flags:
        with open(os.path.join(out, "covariance.json"), "w") as f:
            f.write(est.covariance_json)
        written.append("covariance.json")
    print(f"batch.py: {len(log['t'])} rows, {result['rejected']} rejected; wrote {out}/: {', '.join(written)}")
    return 0


def run_main(name, main):
    """Runs main(sys.argv) as a CLI: its exit code, or 2 with the message on bad input."""
    try:
        sys.exit(main(sys.argv))
    except ValueError as e:
        print(f"{name}: {e}", file=sys.stderr)
        sys.exit(2)


if __name__ == "__main__":
    run_main("batch.py", main)
