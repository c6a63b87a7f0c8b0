#!/usr/bin/env python3
"""Benchmark of sharding on this machine's cores, in one run (not a test).

  tests/bench/bench_shards.py [--bin build/bin/set-inspector] [--trials 2] [--repeats 3] [--out FILE]

Times a reduced paper suite (eval --suite paper --trials N) three ways, interleaved in each repeat:
  one:     unsharded, 1 thread
  two:     unsharded, 2 threads
  shards:  shards 0/2 and 1/2 (1 thread each) at once, then set-inspector merge
and prints the medians and the ratios shards/one and shards/two. It checks that the merged report
is the unsharded one (but for its wall-time line) before it reports. --out writes the table as
markdown (docs/results/sharding.md).
"""
import argparse, os, platform, shutil, statistics, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def timed(fn):
    start = time.monotonic()
    fn()
    return time.monotonic() - start


def report_lines(path):
    with open(os.path.join(path, "report.md")) as f:
        return [line for line in f if not line.startswith("Wall time: ")]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "set-inspector"))
    p.add_argument("--trials", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--out", help="write the table (markdown) here")
    a = p.parse_args()
    if not os.access(a.bin, os.X_OK):
        sys.exit(f"bench_shards: no set-inspector at {a.bin}")
    suite = [a.bin, "eval", "--suite", "paper", "--trials", str(a.trials), "--quiet"]
    times = {"one": [], "two": [], "shards": []}
    work = tempfile.mkdtemp(prefix="bench-shards-")
    try:
        for r in range(a.repeats):
            d = os.path.join(work, str(r))
            os.mkdir(d)
            out = lambda name: os.path.join(d, name)
            times["one"].append(timed(lambda: run(suite + ["--threads", "1", "--out", out("one")])))
            times["two"].append(timed(lambda: run(suite + ["--threads", "2", "--out", out("two")])))

            def sharded():
                shards = [subprocess.Popen(suite + ["--threads", "1", "--shard", f"{i}/2", "--out", out(f"part-{i}")],
                                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for i in range(2)]
                for s in shards:
                    if s.wait() != 0:
                        sys.exit(f"bench_shards: a shard failed: {s.stderr.read().decode()}")
                run([a.bin, "merge", "--out", out("merged"), out("part-0"), out("part-1")])

            times["shards"].append(timed(sharded))
            if report_lines(out("merged")) != report_lines(out("one")):
                sys.exit("bench_shards: the merged report is not the unsharded one")
            print(f"repeat {r + 1}/{a.repeats}: " + ", ".join(f"{k} {v[-1]:.1f} s" for k, v in times.items()),
                  flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    rows = [
        ("unsharded, 1 thread", "one"),
        ("unsharded, 2 threads", "two"),
        ("2 one-thread shards at once + merge", "shards"),
    ]
    text = [
        f"Reduced paper suite (`eval --suite paper --trials {a.trials}`), {a.repeats} repeats interleaved, "
        f"{os.cpu_count()} CPUs ({platform.processor() or platform.machine()}); "
        f"`tests/bench/bench_shards.py --trials {a.trials} --repeats {a.repeats}`.",
        "",
        "| run | median wall s | each repeat (s) |",
        "| --- | --- | --- |",
    ]
    for label, key in rows:
        text.append(f"| {label} | {med[key]:.1f} | {', '.join(f'{t:.1f}' for t in times[key])} |")
    text += [
        "",
        f"Sharded / unsharded 1 thread: {med['shards'] / med['one']:.2f}. "
        f"Sharded / unsharded 2 threads: {med['shards'] / med['two']:.2f}.",
    ]
    print("\n".join(text))
    if a.out:
        with open(a.out, "w") as f:
            f.write("# Sharding on one machine\n\n" + "\n".join(text) + "\n")


if __name__ == "__main__":
    main()
