#!/usr/bin/python3
"""Steps per second of a walk trial stepped from Python (set_inspector.Episode.step, one estimator
tick a call) against the same trial run in C++ (set_inspector.run_scenario, eval's loop), the
estimators truth and kf, one thread: medians of R repetitions and their ratio.

  PYTHONPATH=build/python /usr/bin/python3 tests/bench/bench_python_episode.py [--repetitions R]
"""
import argparse
import statistics
import time

import set_inspector as si


def stepped(seed):
    episode = si.Episode("walk", ["truth", "kf"], driver="truth", seed=seed)
    episode.reset()
    ticks = 0
    start = time.perf_counter()
    while True:
        tick, _, terminated, _, _ = episode.step()
        ticks += tick is not None
        if terminated:
            return ticks, time.perf_counter() - start


def in_cpp(seed):
    start = time.perf_counter()
    si.run_scenario("walk", ["truth", "kf"], drivers=["truth"], trials=1, seed=seed)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    python_rates, cpp_rates = [], []
    for r in range(args.repetitions + 1):  # the first round warms up
        ticks, seconds = stepped(1)
        cpp_seconds = in_cpp(1)
        if r > 0:
            python_rates.append(ticks / seconds)
            cpp_rates.append(ticks / cpp_seconds)
    p, c = statistics.median(python_rates), statistics.median(cpp_rates)
    print(f"walk trial, {ticks} estimator ticks: Python {p:.0f} ticks/s, C++ {c:.0f} ticks/s, "
          f"Python / C++ = {p / c:.2f} (medians of {args.repetitions})")


if __name__ == "__main__":
    main()
