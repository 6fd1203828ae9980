#!/usr/bin/python3
"""Draw bench/per_function.sh's table as the scaling plot of issue 7: milliseconds per inserted
function against the number of points N (log-log), beside what a cost proportional to N would
be from the smallest size.

    bench/plot_per_function.py TABLE.txt -o PLOT.png

TABLE.txt is per_function.sh's per_function.txt. Exit status 0, 1 on bad input, 2 on bad usage.
"""
import argparse
import sys


def read_table(path):
    rows = []
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 5 and parts[0].isdigit() and parts[1].isdigit():
                    try:
                        rows.append((int(parts[1]), float(parts[4]), int(parts[2])))
                    except ValueError:
                        continue  # a size that timed out has text instead of figures
    except OSError as e:
        sys.exit(f"plot_per_function: {path}: {e.strerror}")
    if not rows:
        sys.exit(f"plot_per_function: {path}: no rows of figures (is it per_function.txt?)")
    return rows


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("table")
    parser.add_argument("-o", "--output", required=True)
    args = parser.parse_args(argv)
    rows = read_table(args.table)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = [r[0] for r in rows]
    ms = [r[1] for r in rows]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.loglog(n, ms, "o-", color="#1f77b4", label="measured: ms per inserted function")
    for x, y, f in rows:
        ax.annotate(f"{f:,} fn", (x, y), textcoords="offset points", xytext=(6, -12), fontsize=8)
    ax.loglog(n, [ms[0] * x / n[0] for x in n], "--", color="#d62728",
              label="if each insertion scanned all N points (∝ N)")
    ax.set_xlabel("points per step N")
    ax.set_ylabel("ms per inserted function")
    ax.set_title("Cost per function against N (tornado I-frame, t = 0)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp = args.output + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    import os

    os.replace(tmp, args.output)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
