#!/usr/bin/env python3
"""ctest demo_summary_tiling_test: scripts/demo_summary.py's tiling block on synthetic runs
whose fractions are known.

  demo_summary_test.py WORKDIR

The truth: 20 s at 10 Hz (200 samples, t = 0.0 .. 19.9), force on the samples of two
contacts, t in [2, 4) and [10, 12) (2 s each, 40 samples), contact-free elsewhere (160).
Three estimated runs against it:
  contacts  events [2, 3.95] and [10, 11.95]: exactly the contact samples, so no
            contact-free time inside an event; above_on on the 40 contact samples and 8
            contact-free ones (t in [15, 15.7]): 48/200 = 0.24 of all, 8/160 = 0.05 free
  partial   one event [0, 3.95]: samples 0.0 .. 3.9, 20 of them contact-free: 20/160
  tiling    events [0, 9.95] and [10, 19.9]: every sample, 160/160; no above_on column
and, on their own, a contact that bounces off for 0.3 s (one contact) and for 0.6 s (two).
The sample times are tenths, compared with event ends in hundredths, so no comparison is
closer than 0.05 s: the expected counts are exact and compared with ==, the durations (sums
of tenths) to 1e-9 s.
"""
import importlib.util
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("demo_summary", os.path.join(HERE, "demo_summary.py"))
demo_summary = importlib.util.module_from_spec(spec)
spec.loader.exec_module(demo_summary)

T = [k / 10 for k in range(200)]
FAILED = []


def in_contact(t):
    return 2 <= t < 4 or 10 <= t < 12


def write_csv(path, header, rows):
    with open(path, "w", encoding="utf-8") as f:
        f.write("# synthetic\n" + ",".join(header) + "\n")
        f.writelines(",".join(repr(v) for v in r) + "\n" for r in rows)


def write_run(work, name, events, above_on):
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    write_csv(os.path.join(d, "events.csv"), ["event", "t_start", "t_detect", "t_end"],
              [[i + 1, a, a + 0.2, b] for i, (a, b) in enumerate(events)])
    if above_on is None:
        write_csv(os.path.join(d, "estimate.csv"), ["t", "tau_hat0"], [[t, 0.0] for t in T])
    else:
        write_csv(os.path.join(d, "estimate.csv"), ["t", "tau_hat0", "above_on"],
                  [[t, 0.0, int(above_on(t))] for t in T])
    return d


def expect(what, got, want, tol=0.0):
    ok = (got is None and want is None) or (
        got is not None and want is not None and abs(got - want) <= tol)
    print("demo_summary_test: %s %s: %r (want %r)" % ("ok" if ok else "FAILED", what, got, want))
    if not ok:
        FAILED.append(what)


def check(name, r, want):
    for key, value in want.items():
        tol = 1e-9 if key.endswith("_s") else 0.0  # durations: sums of tenths
        expect("%s.%s" % (name, key), r[key], value, tol)


def bounces():
    """A contact that bounces off for less than CONTACT_GAP_S (0.5 s) is one contact; a
    longer gap makes two. Force on t in [1, 1.2) and from 1.2 + gap to 3 (10 Hz grid)."""
    for gap, want in ((0.3, [(1.0, 3.0)]), (0.6, [(1.0, 1.2), (1.8, 3.0)])):
        t = [k / 10 for k in range(40)]
        free = [not (1 <= x < 1.2 - 1e-9 or 1.2 + gap - 1e-9 <= x < 3 - 1e-9) for x in t]
        got = demo_summary.true_contacts(t, free)
        ok = len(got) == len(want) and all(
            abs(a - c) < 1e-9 and abs(b - d) < 1e-9 for (a, b), (c, d) in zip(got, want))
        print("demo_summary_test: %s bounce gap %.1f s: %r (want %r)"
              % ("ok" if ok else "FAILED", gap, got, want))
        if not ok:
            FAILED.append("bounce gap %.1f s" % gap)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)
    truth = os.path.join(work, "truth_log.csv")
    write_csv(truth, ["t", "q0", "f_ext0", "f_ext1", "f_ext2"],
              [[t, 0.1, 0.3 if in_contact(t) else 0.0, -0.4 if in_contact(t) else 0.0, 0.0]
               for t in T])
    contacts = write_run(work, "contacts", [(2.0, 3.95), (10.0, 11.95)],
                         lambda t: in_contact(t) or 15 <= t <= 15.75)
    partial = write_run(work, "partial", [(0.0, 3.95)], lambda t: False)
    tiling = write_run(work, "tiling", [(0.0, 9.95), (10.0, 19.9)], None)
    common = {"true_contacts": 2, "median_contact_s": 2.0}
    r = demo_summary.tiling_result(contacts, truth)
    check("contacts", r, dict(common, events=2, run_in_events=40 / 200, free_in_events=0.0,
                              median_event_s=1.95, above_on=48 / 200, free_above_on=8 / 160))
    line = demo_summary.tiling_line("pole", r)
    expect("contacts line starts with 0 % contact-free inside an event",
           float(line.startswith("pole: 0 % of the contact-free time inside an event")), 1.0)
    r = demo_summary.tiling_result(partial, truth)
    check("partial", r, dict(common, events=1, run_in_events=40 / 200,
                             free_in_events=20 / 160, median_event_s=3.95, above_on=0.0,
                             free_above_on=0.0))
    r = demo_summary.tiling_result(tiling, truth)
    check("tiling", r, dict(common, events=2, run_in_events=1.0, free_in_events=1.0,
                            median_event_s=(9.95 + 9.9) / 2, above_on=None, free_above_on=None))
    line = demo_summary.tiling_line("pole", r)
    expect("tiling line: 100 % contact-free inside events, above ON n/a",
           float(line.startswith("pole: 100 % of the contact-free time") and
                 "n/a of the samples" in line),
           1.0)
    bounces()
    os.remove(os.path.join(tiling, "events.csv"))
    expect("no events.csv: no tiling block", demo_summary.tiling_result(tiling, truth), None)
    if FAILED:
        sys.exit("demo_summary_test: %d FAILED: %s" % (len(FAILED), ", ".join(FAILED)))
    print("demo_summary_test: all passed")


if __name__ == "__main__":
    main()
