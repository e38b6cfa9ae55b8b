#!/usr/bin/env python3
"""Times two builds of water-ssr against each other, frame by frame.

Usage: scripts/ab-bench.py A_BIN B_BIN [--frames N] [--warmup N] [--json OUT.json]
                           [-- BENCH OPTIONS...]

Both binaries run `water-ssr bench --lockstep` with the same options and take turns one frame
(one round of bench's configurations) at a time, A first in even rounds and B first in odd
ones. A machine whose speed drifts (lavapipe here, by a fifth or more from one minute to the
next: docs/performance.md) then slows both alike, and each of B's frames is compared with A's
frame of the same round (same waves, same configuration, a fraction of a second apart). For
every configuration it prints both builds' median frame, the paired differences B - A (their
median with a 95% bootstrap interval, and their mean), the ratio of the medians and in how
many rounds B was faster, then the same paired medians for each pass. An interval that contains zero means the
two builds are not told apart at this many frames; the same binary as both A and B shows how
wide that is on the machine.

Needs only the Python standard library. Example:
  scripts/ab-bench.py /tmp/before/water-ssr target/release/water-ssr --frames 40 -- \
      --width 1280 --height 720 --method hiz
"""

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile

BOOTSTRAP_RESAMPLES = 4000


def parse_args():
    argv = sys.argv[1:]
    bench = []
    if "--" in argv:
        cut = argv.index("--")
        argv, bench = argv[:cut], argv[cut + 1 :]
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("a", metavar="A_BIN", help="the build compared against (e.g. the one before a change)")
    p.add_argument("b", metavar="B_BIN", help="the build judged")
    p.add_argument("--frames", type=int, default=30, help="timed rounds [default: 30]")
    p.add_argument("--warmup", type=int, default=3, help="untimed rounds first [default: 3]")
    p.add_argument("--json", metavar="OUT.json", help="write every paired frame and the summary here")
    args = p.parse_args(argv)
    if args.json and os.path.exists(args.json):
        p.error(f"--json {args.json} exists; not overwritten")
    if args.frames < 2:
        p.error("--frames must be at least 2")
    if args.warmup < 0:
        p.error("--warmup must not be negative")
    for flag in ("--frames", "--warmup", "--lockstep", "--json", "--trace", "--plot"):
        if any(b == flag or b.startswith(flag + "=") for b in bench):
            p.error(f"bench option {flag} is set by this script; give --frames/--warmup before `--`")
    return args, bench


class Build:
    """One `water-ssr bench --lockstep` process."""

    def __init__(self, name, binary, bench, frames, warmup):
        self.name = name
        self.log = tempfile.TemporaryFile(mode="w+")
        cmd = [binary, "bench", "--lockstep", "--frames", str(frames), "--warmup", str(warmup), *bench]
        try:
            self.proc = subprocess.Popen(
                cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log, text=True, bufsize=1
            )
        except OSError as e:
            sys.exit(f"ab-bench: cannot start {name} ({binary}): {e}")

    def round(self):
        """Lets the build render one round; its JSON line, or None when it has finished."""
        try:
            self.proc.stdin.write("go\n")
            self.proc.stdin.flush()
        except BrokenPipeError:
            return None
        for line in self.proc.stdout:
            if line.startswith("{"):
                return json.loads(line)
        return None

    def finish(self):
        try:
            self.proc.stdin.close()
        except BrokenPipeError:
            pass  # it had finished: the last "go" found no reader
        self.proc.stdout.read()
        if self.proc.wait() != 0:
            self.log.seek(0)
            tail = self.log.read()[-3000:]
            sys.exit(f"ab-bench: {self.name} failed (exit {self.proc.returncode}):\n{tail}")


def key(frame):
    return (frame["width"], frame["height"], frame["method"], frame["trace_res"], frame["fallback"])


def interval(diffs, rng):
    """95% bootstrap interval of the median of `diffs` (the median: a frame now and then takes
    twice as long, and one such frame moves a mean of a few dozen by several per cent)."""
    n = len(diffs)
    medians = sorted(statistics.median(rng.choices(diffs, k=n)) for _ in range(BOOTSTRAP_RESAMPLES))
    return medians[int(0.025 * BOOTSTRAP_RESAMPLES)], medians[int(0.975 * BOOTSTRAP_RESAMPLES) - 1]


def summarise(pairs, rng):
    a = [p[0]["frame"] for p in pairs]
    b = [p[1]["frame"] for p in pairs]
    d = [y - x for x, y in zip(a, b)]
    lo, hi = interval(d, rng)
    names = sorted(set(pairs[0][0]["passes"]) | set(pairs[0][1]["passes"]))
    passes = {}
    for name in names:
        pa = [p[0]["passes"].get(name, 0.0) for p in pairs]
        pb = [p[1]["passes"].get(name, 0.0) for p in pairs]
        passes[name] = {
            "a_median": statistics.median(pa),
            "b_median": statistics.median(pb),
            "diff_median": statistics.median([y - x for x, y in zip(pa, pb)]),
        }
    return {
        "rounds": len(pairs),
        "a_median": statistics.median(a),
        "b_median": statistics.median(b),
        "diff_median": statistics.median(d),
        "diff_median_95": [lo, hi],
        "diff_mean": statistics.fmean(d),
        "b_faster": sum(1 for x in d if x < 0),
        "passes": passes,
    }


def report(summaries):
    print("| size | method | trace res | fallback | A median | B median | B-A median [95%] | B-A mean | B/A medians | B faster |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|")
    for (w, h, method, res, fallback), s in summaries.items():
        lo, hi = s["diff_median_95"]
        print(
            f"| {w}x{h} | {method} | {res} | {fallback} | {s['a_median']:.2f} | {s['b_median']:.2f} | "
            f"{s['diff_median']:+.2f} [{lo:+.2f}, {hi:+.2f}] | {s['diff_mean']:+.2f} | {s['b_median'] / s['a_median']:.3f} | "
            f"{s['b_faster']}/{s['rounds']} |"
        )
    print("\nms of GPU time per frame (bench's frame); B-A: paired by round. Per pass, medians (A, B, of B-A):")
    for (w, h, method, res, fallback), s in summaries.items():
        cells = ", ".join(
            f"{n} {p['a_median']:.1f}/{p['b_median']:.1f}/{p['diff_median']:+.1f}" for n, p in s["passes"].items()
        )
        print(f"- {w}x{h} {method} {res} {fallback}: {cells or 'no pass times (no timestamps)'}")


def main():
    args, bench = parse_args()
    builds = [Build("A", args.a, bench, args.frames, args.warmup), Build("B", args.b, bench, args.frames, args.warmup)]
    pairs = {}
    rounds = 0
    while True:
        order = builds if rounds % 2 == 0 else builds[::-1]
        got = {b.name: b.round() for b in order}
        if got["A"] is None or got["B"] is None:
            if (got["A"] is None) != (got["B"] is None):
                for b in builds:
                    b.finish()
                sys.exit("ab-bench: the two builds ran different numbers of rounds (do they take the same options?)")
            break
        rounds += 1
        print(f"\rround {rounds}", end="", file=sys.stderr, flush=True)
        if got["A"]["warmup"]:
            continue
        for fa, fb in zip(got["A"]["frames"], got["B"]["frames"]):
            if key(fa) != key(fb):
                sys.exit(f"ab-bench: the builds rendered different configurations: {key(fa)} and {key(fb)}")
            pairs.setdefault(key(fa), []).append((fa, fb))
    print(file=sys.stderr)
    for b in builds:
        b.finish()
    if not pairs:
        sys.exit("ab-bench: no timed rounds")
    rng = random.Random(1)
    summaries = {k: summarise(v, rng) for k, v in pairs.items()}
    report(summaries)
    if args.json:
        out = {
            "a": args.a,
            "b": args.b,
            "bench": bench,
            "runs": [
                {"size": [k[0], k[1]], "method": k[2], "trace_res": k[3], "fallback": k[4], **s, "frames": pairs[k]}
                for k, s in summaries.items()
            ],
        }
        with open(args.json, "x") as f:
            json.dump(out, f, indent=1)
        print(f"wrote {args.json}", file=sys.stderr)


if __name__ == "__main__":
    main()
