#!/usr/bin/python3
"""Temporal coding, Table 1 again: independent (IE), the paper's rules and rate-driven modes.

    /usr/bin/python3 bench/temporal.py [--size 32] [--steps 100] [-o out/temporal] [--threads N]

Generates six data sets (size³ points × steps each) — the tornado at normal speed, ten times
slower (--time-scale 0.1) and still (--time-scale 0), the turbulence, the moving Gaussians and the
slowly heating room (gen heating, --normalize range as a real simulation would be) — and encodes
each three ways at e_th 0.05, GOF 16: --temporal ie, --modes paper, --modes rate (the default).
Then the tornado and the slow tornado again with --gof 100 (rate). Every file is checked by
`funcvol verify` (errors recomputed from the file), which also prints the temporal-difference
error D(t) = max |(f̂(t) − f̂(t−1)) − (f(t) − f(t−1))| at I- and P-frames. Last, the tornado at
every t + ½ (build/bench/bench_half_steps): the file at time t + ½ (eval --time) against linear
interpolation of the decoded steps and of the raw data.

Prints one row per data set: file bytes of each encoding, the rate encoding's frames by kind,
functions stored, whether every step met e_th, and D(t) at I- and P-frames; then issue 14's
targets, each with its figure and "met" or "NOT met". Bytes are file sizes (header, META and
index included); KB = 1000 bytes. Writes DIR/temporal.txt (the table), DIR/<set>_<coding>.fvol
and .csv, and DIR/bytes.png (scripts/report: tornado bytes per step by frame kind).
Times are printed, never asserted. Exit status 0 when every encoding ran, whatever the numbers;
1 when a tool failed. FUNCVOL=path overrides the binary (default build/funcvol).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FV = os.environ.get("FUNCVOL", os.path.join(ROOT, "build", "funcvol"))
KINDS = ("skip", "update", "residual", "re-optimise", "independent")
E_TH = 0.05


def run(args):
    result = subprocess.run(args, capture_output=True, text=True)
    return result.returncode, result.stdout, result.stderr


def fail(message):
    print(f"bench/temporal.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def generate(out, name, dataset, size, steps, extra):
    folder = os.path.join(out, name)
    code, _, err = run([FV, "gen", dataset, "--size", str(size), "--steps", str(steps), "-o",
                        folder, "--force"] + extra)
    if code != 0:
        fail(f"gen {dataset}: {err.strip()}")
    return folder


def encode(out, data, name, coding, normalize, threads, gof=16):
    """One encoding and its verification; returns a dict of figures."""
    stem = os.path.join(out, f"{name}_{coding}")
    args = [FV, "encode", data, "-o", stem + ".fvol", "--normalize", normalize, "--error",
            str(E_TH), "--gof", str(gof), "--stats", stem + ".csv", "--force", "--threads",
            str(threads)]
    if coding == "ie":
        args += ["--temporal", "ie"]
    elif coding.startswith("paper"):
        args += ["--modes", "paper"]
    else:
        args += ["--modes", "rate"]
    start = time.time()
    code, out_text, err = run(args)
    seconds = time.time() - start
    if not os.path.exists(stem + ".fvol"):
        fail(f"encode {name} {coding} (exit {code}): {err.strip()}")
    code_i, info_text, err_i = run([FV, "info", stem + ".fvol", "--json"])
    if code_i != 0:
        fail(f"info {stem}.fvol: {err_i.strip()}")
    info = json.loads(info_text)
    code_v, verify_text, _ = run([FV, "verify", stem + ".fvol", data])
    d_i = re.search(r"D\(t\) mean: I-frames ([0-9.]+) over (\d+)", verify_text)
    d_p = re.search(r"P-frames ([0-9.]+) over (\d+)", verify_text)
    kinds = {k: 0 for k in KINDS}
    for frame in info["frames"]:
        kinds[frame["kind"]] += 1
    return {
        "bytes": os.path.getsize(stem + ".fvol"),
        "functions": info["functions"],
        "kinds": kinds,
        "verified": code_v == 0,
        "d_i": float(d_i.group(1)) if d_i else None,
        "d_p": float(d_p.group(1)) if d_p else None,
        "seconds": seconds,
        "summary": out_text.strip().splitlines()[-1] if out_text.strip() else "",
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", type=int, default=32)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "temporal"))
    parser.add_argument("--threads", type=int, default=0)
    args = parser.parse_args()
    if args.size < 4 or args.steps < 2:
        fail("--size must be ≥ 4 and --steps ≥ 2")
    if not os.access(FV, os.X_OK):
        fail(f"{FV}: not found or not executable (build with 'ninja -C build' or set FUNCVOL)")
    out = args.output
    os.makedirs(out, exist_ok=True)
    sets = [  # name, generator, extra gen flags, normalisation
        ("tornado", "tornado", [], "max"),
        ("slow", "tornado", ["--time-scale", "0.1"], "max"),
        ("still", "tornado", ["--time-scale", "0"], "max"),
        ("turbulence", "turbulence", [], "max"),
        ("gaussians", "gaussians", [], "max"),
        ("heating", "heating", [], "range"),
    ]
    rows = {}
    for name, dataset, extra, normalize in sets:
        print(f"temporal: {name} ...", file=sys.stderr, flush=True)
        data = generate(out, name, dataset, args.size, args.steps, extra)
        rows[name] = {c: encode(out, data, name, c, normalize, args.threads)
                      for c in ("ie", "paper", "rate")}
        if name in ("tornado", "slow"):
            rows[name]["rate_gof100"] = encode(out, data, name, "rate_gof100", normalize,
                                               args.threads, gof=100)
            rows[name]["paper_gof100"] = encode(out, data, name, "paper_gof100", normalize,
                                                args.threads, gof=100)

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(": ", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines = []
    say = lines.append
    say(f"Temporal coding: {args.size}^3 points x {args.steps} steps, e_th {E_TH}, GOF 16 "
        f"unless noted; {os.cpu_count()} cores ({cpu})")
    say("bytes = .fvol file size; kinds of the rate encoding: skip/update/residual/re-optimise/"
        "independent")
    say("")
    say(f"{'data set':<13}{'IE':>10}{'paper':>10}{'rate':>10}{'rate/IE':>9}  "
        f"{'rate kinds s/u/r/o/i':<22}{'functions IE/paper/rate':>25}  {'verify':<7}"
        f"{'D(t) I':>9}{'D(t) P':>9}")
    for name, r in rows.items():
        k = r["rate"]["kinds"]
        kinds = "/".join(str(k[x]) for x in KINDS)
        functions = "/".join(f"{r[c]['functions']:,}" for c in ("ie", "paper", "rate"))
        ok = all(r[c]["verified"] for c in r)
        d_i, d_p = r["rate"]["d_i"], r["rate"]["d_p"]
        say(f"{name:<13}{r['ie']['bytes']:>10,}{r['paper']['bytes']:>10,}{r['rate']['bytes']:>10,}"
            f"{r['rate']['bytes'] / r['ie']['bytes']:>9.3f}  {kinds:<22}{functions:>25}  "
            f"{'ok' if ok else 'FAILED':<7}"
            f"{(f'{d_i:.4f}' if d_i is not None else '-'):>9}"
            f"{(f'{d_p:.4f}' if d_p is not None else '-'):>9}")
    say("")
    for name in ("tornado", "slow"):
        for c in ("paper_gof100", "rate_gof100"):
            r = rows[name][c]
            k = "/".join(str(r["kinds"][x]) for x in KINDS)
            say(f"{name} --gof 100 {c.split('_')[0]:<6} {r['bytes']:>10,} bytes, kinds {k}, "
                f"{r['functions']:,} functions, verify {'ok' if r['verified'] else 'FAILED'}")
    say("")
    say("encode seconds (wall clock, reading included): " + ", ".join(
        f"{name} {r['ie']['seconds']:.0f}/{r['paper']['seconds']:.0f}/{r['rate']['seconds']:.0f}"
        for name, r in rows.items()) + " (IE/paper/rate)")
    say("")
    target_lines = ["", "Issue 14 targets" + ("" if (args.size, args.steps) == (32, 100) else
                                             " (set for 32^3 x 100; this run is smaller)") + ":"]
    target = target_lines.append
    worse = [n for n, r in rows.items() if r["rate"]["bytes"] > r["ie"]["bytes"]]
    target(f"  DE (rate) never more bytes than IE: "
        f"{'met' if not worse else 'NOT met on ' + ', '.join(worse)}"
        f" (paper rules more than IE on: "
        f"{', '.join(n for n, r in rows.items() if r['paper']['bytes'] > r['ie']['bytes']) or 'none'})")
    b = rows["tornado"]["rate"]["bytes"]
    target(f"  tornado DE <= 32 KB: {b / 1000:.1f} KB: {'met' if b <= 32000 else 'NOT met'}")
    ratio = rows["slow"]["rate_gof100"]["bytes"] / rows["tornado"]["rate_gof100"]["bytes"]
    target(f"  slow tornado <= 20 % of normal speed, both --gof 100: {100 * ratio:.1f} %: "
        f"{'met' if ratio <= 0.2 else 'NOT met'}")
    t = rows["tornado"]["rate"]
    if t["d_i"] is not None and t["d_p"]:
        pop = t["d_i"] / t["d_p"]
        target(f"  tornado mean D(t) at I-frames <= 1.1 x P-frames: {t['d_i']:.4f} / {t['d_p']:.4f}"
            f" = {pop:.2f}x: {'met' if pop <= 1.1 else 'NOT met'}"
            f" (paper rules: {rows['tornado']['paper']['d_i']:.4f} / "
            f"{rows['tornado']['paper']['d_p']:.4f})")
    half = os.path.join(ROOT, "build", "bench", "bench_half_steps")
    if os.access(half, os.X_OK):
        for c in ("rate", "paper"):
            code, half_text, err = run([half, os.path.join(out, f"tornado_{c}.fvol")])
            if code != 0:
                fail(f"bench_half_steps: {err.strip()}")
            say("")
            say(f"tornado, {c} modes: " + half_text.strip())
            if c == "rate":
                rows_ = {l.split("  ")[0].strip(): l.split()[-2:] for l in half_text.splitlines()
                         if l.startswith(("continuous", "linear"))}
                cont = [float(v) for v in rows_["continuous (eval --time)"]]
                dec = [float(v) for v in rows_["linear, decoded steps"]]
                raw = [float(v) for v in rows_["linear, raw data"]]
                target_lines.append(
                    f"  tornado at t + 1/2: max {cont[0]:.4f} vs raw linear {raw[0]:.4f}: "
                    f"{'met' if cont[0] < raw[0] else 'NOT met'}; RMS {cont[1]:.4f} vs decoded "
                    f"linear {dec[1]:.4f}: {'met' if cont[1] < dec[1] else 'NOT met'}")
    else:
        say(f"(no {half}: build it with 'ninja -C build' for the half-step figures)")
    lines.extend(target_lines)
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(out, "temporal.txt"), "w") as f:
        f.write(text + "\n")
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "report"),
                    *(os.path.join(out, f"tornado_{c}.csv") for c in ("ie", "paper", "rate")),
                    "--labels", "IE,paper rules,rate", "--title",
                    f"tornado {args.size}³ × {args.steps}, e_th {E_TH}", "-o", out],
                   check=False, stdout=subprocess.DEVNULL)
    return 0


if __name__ == "__main__":
    sys.exit(main())
