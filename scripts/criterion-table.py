#!/usr/bin/env python3
"""Prints the latest criterion results under target/criterion as a markdown
table: benchmark, particles, mean time per iteration, particle-steps/s.

    cargo bench --bench step && python3 scripts/criterion-table.py
"""
import json
import pathlib
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
rows = []
for est in sorted(root.glob("**/new/estimates.json")):
    bench = json.loads((est.parent / "benchmark.json").read_text())
    mean_ns = json.loads(est.read_text())["mean"]["point_estimate"]
    n = int(bench.get("value_str") or 0)
    rows.append((bench["group_id"], bench["function_id"], n, mean_ns))
print("| group | benchmark | particles | mean time | particle-steps/s |")
print("|---|---|---:|---:|---:|")
for group, func, n, ns in rows:
    t = f"{ns / 1e6:.2f} ms" if ns >= 1e6 else f"{ns / 1e3:.1f} us"
    print(f"| {group} | {func} | {n} | {t} | {n / (ns * 1e-9):.3e} |")
