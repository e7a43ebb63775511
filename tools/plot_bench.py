#!/usr/bin/python3
"""FPS versus DDIM steps, log-log, from `bench/compare --json` or `sigcl bench --json`, with the
paper's RTX 3090 figures (Table 1) as reference marks; the device is named in the title.

  /usr/bin/python3 tools/plot_bench.py RESULTS.json [MORE.json ...] --out fps.png

A compare file gives one line per peer (filled markers: measured; hollow: from the peer's
fixed + per-step fit); a bench file gives one sigcl line per window count (no JMI tags).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_RTX3090 = {1000: 55, 100: 547, 20: 2802}  # SiGnature Table 1, FPS
STYLE = {"sigcl": ("tab:blue", "o"), "onnxruntime": ("tab:orange", "s"), "pytorch": ("tab:green", "^")}


def model_of(doc):
    return os.path.basename(doc["model"] if doc.get("format") == "sigcl-compare-1" else doc["model"]["path"])


def series_of(doc):
    """(label, kind, [(steps, fps, measured)]) lines and the device of one results file."""
    fmt = doc.get("format")
    if fmt == "sigcl-compare-1":
        lines = []
        for name, peer in doc["peers"].items():
            pts = [(r["steps"], r["fps"], r["source"] == "direct") for r in peer["results"]]
            lines.append((f"{name} ({doc['windows']} windows)", name, pts))
        return lines, device_name(doc["device"], doc.get("platform"))
    if fmt == "sigcl-bench-1":
        by_windows = {}
        for r in doc["records"]:
            if r["jmi_tags"] == 0:
                by_windows.setdefault(r["windows"], []).append((r["steps"], r["fps"]["median"], True))
        lines = [(f"sigcl ({w} window{'s' if w > 1 else ''})", "sigcl", pts) for w, pts in sorted(by_windows.items())]
        return lines, device_name(doc["device"]["name"], doc["device"].get("platform"))
    raise SystemExit(f"plot_bench: unknown results format {fmt!r} (expected sigcl-compare-1 or sigcl-bench-1)")


def device_name(name, platform):
    short = {"Portable Computing Language": "PoCL"}.get(platform, platform)
    return f"{name} ({short})" if short else name


def plot(docs, out, title=None):
    fig, ax = plt.subplots(figsize=(7, 4.8), dpi=100)
    devices = []
    shade = {}  # later lines of the same peer are paler
    several_models = len({model_of(d) for d in docs}) > 1
    any_fit = False
    for index, doc in enumerate(docs):
        style = ("-", "--", ":", "-.")[index % 4]  # one line style per results file
        lines, device = series_of(doc)
        devices.append(device)
        for label, kind, pts in lines:
            if several_models:
                label += f", {model_of(doc)}"
            pts = sorted(pts)
            color, marker = STYLE.get(kind, ("tab:gray", "D"))
            n = shade.get(kind, 0)
            shade[kind] = n + 1
            alpha = max(0.35, 1.0 - 0.25 * n)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, color=color, alpha=alpha, lw=1.5,
                    label=label)
            for k, fps, measured in pts:
                any_fit |= not measured
                ax.plot(k, fps, marker=marker, color=color, alpha=alpha, ms=7,
                        markerfacecolor=color if measured else "white")
    ks = sorted(PAPER_RTX3090)
    ax.plot(ks, [PAPER_RTX3090[k] for k in ks], "k*--", ms=11, lw=0.8, label="paper, RTX 3090 (Table 1)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("DDIM steps")
    ax.set_ylabel("FPS (motion frames per second)")
    ax.grid(True, which="both", alpha=0.3)
    device = ", ".join(dict.fromkeys(devices))
    ax.set_title(title or f"SiGnature FPS vs DDIM steps on {device}", fontsize=9)
    if any_fit:
        ax.plot([], [], "o", color="gray", markerfacecolor="white", label="hollow: from the fixed + per-step fit")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+", help="JSON from bench/compare or sigcl bench")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--title")
    args = ap.parse_args(argv)
    docs = []
    for path in args.results:
        with open(path) as f:
            docs.append(json.load(f))
    plot(docs, args.out, args.title)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
