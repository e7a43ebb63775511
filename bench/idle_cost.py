"""What a run costs after the machine sat idle, per peer (docs/bench.md).

  .venv/bin/python bench/idle_cost.py --model F.onnx [--windows B] [--steps 2,20] [--rounds R]
                                     [--pause S] [--peers sigcl,onnxruntime] [--sigcl build/sigcl]

bench/compare runs each peer after it sat idle while the others ran. This times each peer's run
right after its own previous run (a 20 ms gap) and after a pause of --pause seconds, alternating,
and prints the medians: the difference is the cold start that every run of bench/compare pays.
"""
import argparse
import importlib.util
import os
import time

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("compare", os.path.join(HERE, "compare.py"))
compare = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare)

WARM_GAP_SECONDS = 0.02


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", required=True)
    ap.add_argument("--windows", type=int, default=1)
    ap.add_argument("--steps", type=compare.int_list, default=[2, 20])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--pause", type=float, default=1.0, help="idle seconds before a cold run (default 1)")
    ap.add_argument("--peers", default="sigcl,onnxruntime")
    ap.add_argument("--sigcl", default=os.path.join(compare.ROOT, "build", "sigcl"))
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    args = ap.parse_args()
    args.device, args.baseline = None, None
    names = compare.peer_names(ap, args.peers)
    peers = {n: compare.start_peer(args, n) for n in names}
    try:
        for n in names:
            for k in args.steps:
                peers[n].run(k)  # warm-up: kernels built, pools started
        seconds = {}
        print(f"load before {compare.load_average()}")
        for _ in range(args.rounds):
            for k in args.steps:
                for n in names:
                    for gap in (WARM_GAP_SECONDS, args.pause):
                        peers[n].run(k)
                        time.sleep(gap)
                        seconds.setdefault((n, k, gap), []).append(peers[n].run(k))
        print(f"load after {compare.load_average()}")
        for n in names:
            for k in args.steps:
                warm = compare.median(seconds[(n, k, WARM_GAP_SECONDS)])
                cold = compare.median(seconds[(n, k, args.pause)])
                print(f"{n:12s} K={k:<4d} after its own run {warm:.4f} s, after {args.pause:g} s idle "
                      f"{cold:.4f} s: +{(cold - warm) * 1e3:.1f} ms")
    finally:
        for p in peers.values():
            p.close()


if __name__ == "__main__":
    main()
