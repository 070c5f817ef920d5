#!/usr/bin/env python3
"""A Markdown table of Google Benchmark results side by side: one column per JSON file (written by
a benchmark binary with --benchmark_out=FILE --benchmark_out_format=json), the median real time
of each benchmark (the median aggregate when the file holds repetitions, else the single run).

usage: bench-table.py LABEL=FILE [LABEL=FILE ...]
"""
import json
import sys


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") != "median":
                continue
        elif name in out:
            continue
        out[name] = (b["real_time"], b["time_unit"])
    return out, data.get("context", {})


def main(args):
    if not args or any("=" not in a for a in args):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    columns = []
    for a in args:
        label, path = a.split("=", 1)
        columns.append((label, *medians(path)))
    names = []
    for _, values, _ in columns:
        names += [n for n in values if n not in names]
    print("| benchmark | " + " | ".join(label for label, _, _ in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for n in names:
        cells = []
        for _, values, _ in columns:
            cells.append("%.3g %s" % values[n] if n in values else "")
        print("| %s | %s |" % (n, " | ".join(cells)))
    for label, _, context in columns:
        print("\n%s: %s, %s CPUs at %s MHz, %s" % (
            label, context.get("host_name", "?"), context.get("num_cpus", "?"),
            context.get("mhz_per_cpu", "?"), context.get("date", "?")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
