"""sigcl against ONNX Runtime and the PyTorch reference, in one run (docs/bench.md).

  bench/compare --model F.onnx [--windows B] [--steps 1000,100,20] [--fit-steps 2,10]
                [--repeats R] [--budget S] [--max-direct-seconds S] [--peers sigcl,onnxruntime,pytorch]
                [--sigcl build/sigcl] [--device D] [--threads N] [--json out.json]

Every peer generates the same utterance shape (B Double-Take windows, no tags) with the same
DDIM steps. Each is first timed at the --fit-steps, which gives t(K) = fixed + K · per_step by
least squares; a requested K is then measured directly when the fit predicts it within
--max-direct-seconds, else its FPS comes from the fit (marked * in the table). sigcl is fitted
the same way, and where it has both, the table shows the fit against the direct measurement.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, os.path.join(ROOT, "bench"))

from fitting import fit_then_direct  # noqa: E402
PYTHON_PEERS = ("onnxruntime", "pytorch")


def int_list(text):
    values = [int(s) for s in text.split(",") if s.strip()]
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"expected comma-separated positive integers, got {text!r}")
    return values


def run_sigcl(args, steps):
    """`sigcl bench --json` at these step counts: the report and {"steps", "seconds"} per K."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        cmd = [args.sigcl, "bench", "--quiet", "--model", args.model, "--windows", str(args.windows),
               "--steps", ",".join(map(str, steps)), "--repeats", str(args.repeats),
               "--budget", str(args.budget), "--profile-steps", str(args.profile_steps), "--json", out]
        if args.device:
            cmd += ["--device", args.device]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            report = json.load(f)
    runs = [{"steps": r["steps"], "seconds": r["seconds_each"]} for r in report["records"]]
    return report, runs


def measure_sigcl(args, log):
    reports = []

    def measure(steps):
        report, runs = run_sigcl(args, steps)
        reports.append(report)
        return runs

    frames = frames_of(args)
    fit = fit_then_direct(measure, args.fit_steps, args.steps, args.max_direct_seconds, frames,
                          lambda line: log(f"sigcl: {line}"))
    return {"frames": frames, "settings": {"device": reports[0]["device"]},
            "bench": reports[-1], **fit}


def measure_python_peer(args, peer):
    cmd = [sys.executable, os.path.join(ROOT, "bench", "peers.py"), "--peer", peer, "--model", args.model,
           "--windows", str(args.windows), "--steps", ",".join(map(str, args.steps)),
           "--fit-steps", ",".join(map(str, args.fit_steps)),
           "--max-direct-seconds", str(args.max_direct_seconds),
           "--repeats", str(args.repeats), "--budget", str(args.budget), "--threads", str(args.threads)]
    done = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True)
    return json.loads(done.stdout)


def frames_of(args):
    """The utterance's frames for --windows, from the model's W and H (as sigcl bench does)."""
    import onnx
    from onnx_reference import config_from_metadata

    cfg = config_from_metadata(onnx.load(args.model, load_external_data=False))
    return cfg.window + (args.windows - 1) * (cfg.window - cfg.overlap)


def print_table(report, out=sys.stdout):
    peers = report["peers"]
    steps = report["steps"]
    print(f"model {report['model']} ({'UNTRAINED' if report['untrained'] else 'trained'}): "
          f"{report['windows']} window(s) = {report['frames']} frames; device {report['device']}; "
          f"{report['threads']} threads for the Python peers", file=out)
    print(f"fit: t(K) = fixed + K · per_step from medians at K = {report['fit_steps']}; "
          "* = FPS from the fit (not measured at that K)", file=out)
    head = f"{'':18s} {'fixed s':>8s} {'s/step':>8s}" + "".join(f" {'FPS@' + str(k):>11s}" for k in steps)
    print(head, file=out)
    for name, p in peers.items():
        cells = "".join(f" {r['fps']:10.2f}{'*' if r['source'] == 'fit' else ' '}" for r in p["results"])
        print(f"{name:18s} {p['fixed_seconds']:8.3f} {p['per_step_seconds']:8.4f}{cells}", file=out)
    for peer, ratios in report["ratios"].items():
        cells = "".join(f" {r:10.2f}x" for r in ratios)
        print(f"{'sigcl/' + peer:18s} {'':8s} {'':8s}{cells}", file=out)
    for name, p in peers.items():
        checks = [(r["steps"], r["fps"], r["fit_fps"]) for r in p["results"] if r["source"] == "direct"]
        if checks:
            print(f"{name} cross-check, direct vs fit FPS: " +
                  ", ".join(f"K={k}: {d:.2f} vs {f:.2f} ({f / d - 1:+.1%})" for k, d, f in checks), file=out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True)
    ap.add_argument("--windows", type=int, default=2, help="Double-Take windows (default 2)")
    ap.add_argument("--steps", type=int_list, default=[1000, 100, 20], help="default 1000,100,20")
    ap.add_argument("--fit-steps", type=int_list, default=[2, 10], help="default 2,10")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs per step count (default 3)")
    ap.add_argument("--budget", type=float, default=30.0,
                    help="seconds per step count: fewer repeats when they would not fit (default 30)")
    ap.add_argument("--max-direct-seconds", type=float, default=120.0,
                    help="measure K directly when the fit predicts at most this per run (default 120)")
    ap.add_argument("--profile-steps", type=int, default=20, help="sigcl's profiled run (default 20)")
    ap.add_argument("--peers", default="sigcl,onnxruntime,pytorch")
    ap.add_argument("--sigcl", default=os.path.join(ROOT, "build", "sigcl"))
    ap.add_argument("--device", help="sigcl's OpenCL device")
    ap.add_argument("--threads", type=int, default=os.cpu_count(), help="Python peers' threads (default: cores)")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    peers = [p.strip() for p in args.peers.split(",") if p.strip()]
    for p in peers:
        if p not in ("sigcl",) + PYTHON_PEERS:
            ap.error(f"--peers: unknown peer {p!r} (sigcl, onnxruntime, pytorch)")
    if len(set(args.fit_steps)) < 2:
        ap.error("--fit-steps needs two different step counts")
    if "sigcl" in peers and not os.access(args.sigcl, os.X_OK):
        ap.error(f"--sigcl {args.sigcl} is not an executable: build sigcl first (tools/build.sh)")

    def log(line):
        print(f"compare: {line}", file=sys.stderr, flush=True)

    results = {p: measure_sigcl(args, log) if p == "sigcl" else measure_python_peer(args, p) for p in peers}
    frames = {r["frames"] for r in results.values()}
    if len(frames) != 1:
        raise SystemExit(f"compare: peers generated different frame counts {frames}")
    sig = results.get("sigcl")
    report = {
        "format": "sigcl-compare-1",
        "model": args.model,
        "untrained": sig["bench"]["untrained"] if sig else None,
        "device": sig["bench"]["device"]["name"] if sig else "CPU",
        "platform": sig["bench"]["device"]["platform"] if sig else None,
        "windows": args.windows, "frames": frames.pop(), "steps": args.steps,
        "fit_steps": args.fit_steps, "threads": args.threads, "peers": results,
        "ratios": {p: [s["fps"] / o["fps"] for s, o in zip(sig["results"], results[p]["results"])]
                   for p in peers if p != "sigcl" and sig},
        "paper_rtx3090_fps": {"1000": 55, "100": 547, "20": 2802},
    }
    print_table(report)
    if args.json:
        tmp = args.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(report, f, indent=2)
        os.replace(tmp, args.json)
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
