#!/usr/bin/env python3
# summarize.py: sums and ranks the per-compile CPU times logged by time_cxx.sh.
#
#   summarize.py LOG [--top N]   prints total user+sys CPU, the top N outputs by CPU and by memory
import argparse
import collections


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("log")
    ap.add_argument("--top", type=int, default=25)
    args = ap.parse_args()
    rows = []
    with open(args.log) as f:
        for line_no, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) < 4:
                raise SystemExit(f"{args.log}:{line_no}: expected 'user sys rss output', got {line!r}")
            rows.append((float(parts[0]) + float(parts[1]), int(parts[2]), parts[3]))
    total = sum(r[0] for r in rows)
    groups = collections.defaultdict(float)
    for cpu, _, out in rows:
        kind = "link" if "/bin/" in out or out.endswith(".a") else out.split("/obj/")[-1].split("/")[0] \
            if "/obj/" in out else "other"
        groups[kind] += cpu
    print(f"{len(rows)} invocations, {total:.1f} s CPU (user+sys) = {total / 60:.1f} CPU min")
    print("by area: " + ", ".join(f"{k} {v:.0f} s" for k, v in sorted(groups.items(), key=lambda x: -x[1])))
    print(f"\ntop {args.top} by CPU (s, peak MiB, output):")
    for cpu, rss, out in sorted(rows, key=lambda r: -r[0])[:args.top]:
        print(f"  {cpu:7.1f} {rss / 1024:7.0f}  {out}")
    print(f"\ntop {min(10, args.top)} by peak memory:")
    for cpu, rss, out in sorted(rows, key=lambda r: -r[1])[:min(10, args.top)]:
        print(f"  {cpu:7.1f} {rss / 1024:7.0f}  {out}")


if __name__ == "__main__":
    main()
