#!/usr/bin/env python3
"""Streaming: one Estimator.update per motion-capture sample, as a lab's acquisition loop
(a ROS 2 callback, a Motive NatNet client) would call it. Here the samples come from a log
file, one row at a time; replace the loop's source with your own.

  PYTHONPATH=build/python python3 examples/python/stream.py --model=M.yaml --log=LOG.csv \
      --calibration_log=FREE.csv [--gp=gp.yaml --observer=learned --gamma0=0.5 --point=3:1 ...]

Any softdob_estimate flag is a keyword argument of softdob.Estimator by the same name.
Prints each contact event as the detector declares and ends it, and the tip force at the
end. Exit 2 on bad input (the CLI's message).
"""
import softdob
from batch import parse_flags, run_main


def main(argv):
    flags = parse_flags(argv[1:])
    model = softdob.Model.load(flags.pop("model"))
    log = softdob.read_log(model, flags.pop("log"))
    flags.pop("out", None)
    est = softdob.Estimator(model, **flags)
    for t, q, u in zip(log["t"], log["q"], log["u"]):  # one mocap sample at a time
        r = est.update(t, q, u)
        if r.event_declared:
            print(f"t = {t:7.2f} s  contact declared (statistic {r.statistic:.1f})")
        if r.closed_event >= 0:
            events = est.events()
            e = dict(zip(events["columns"], events["table"][r.closed_event]))
            where = f", segment {e['segment']:.0f} at s = {e['s']:.2f}, |f| = {e['f_norm']:.2f} N" if "segment" in e else ""
            print(f"t = {t:7.2f} s  contact ended ({e['t_start']:.2f} .. {e['t_end']:.2f} s{where})")
    est.finish()
    print(f"{len(log['t'])} samples; last f_hat at the first point {r.forces[0].round(3)} N")
    return 0


if __name__ == "__main__":
    run_main("stream.py", main)
