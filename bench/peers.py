"""The Python peers of `bench/compare` (docs/bench.md): ONNX Runtime and the PyTorch reference,
each driving the reference sampler's loop (tools/reference_sampler.py: DDIM, Philox noise,
Double-Take handshake) with its own denoiser call, on the same synthetic utterance shape as
`sigcl bench --windows B`.

One peer per process, so thread pools and BLAS settings never meet, kept alive so that
bench/compare can interleave the peers' runs:
  python bench/peers.py --peer onnxruntime|pytorch --model F.onnx --windows B [--threads N]
loads the model, warms up, prints one JSON line (settings, frames); then for every line K read
from stdin it generates once with K steps and prints {"steps": K, "seconds": t}.
"""
import argparse
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))

FRAMES_PER_WORD = 12  # as bench/synthetic.cpp: ~0.4 s words
AUDIO_STD = 0.1


def set_thread_env(threads):
    """Before torch or onnxruntime is imported: BLAS and OpenMP pools of `threads`, and OpenMP
    threads that sleep when idle (spinning OpenMP and OpenBLAS threads on the same cores
    measured 2-3x slower on this machine)."""
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    os.environ["OMP_NUM_THREADS"] = str(threads)
    os.environ["OPENBLAS_NUM_THREADS"] = str(threads)


def synthetic_utterance(cfg, windows, seed):
    import numpy as np
    from reference_sampler import Utterance

    frames = cfg.window + (windows - 1) * (cfg.window - cfg.overlap)
    rng = np.random.default_rng(seed)
    audio = (AUDIO_STD * rng.standard_normal(frames * cfg.samples_per_frame)).astype(np.float32)
    low = min(2, len(cfg.vocab) - 1)
    words = rng.integers(low, len(cfg.vocab), (frames + FRAMES_PER_WORD - 1) // FRAMES_PER_WORD)
    tokens = np.repeat(words, FRAMES_PER_WORD)[:frames].astype(np.int64)
    return Utterance(audio=audio, text_tokens=tokens)


class OrtDenoiser:
    """The ONNX file in an ONNX Runtime CPU session, called like the torch reference."""

    def __init__(self, path, threads):
        import onnx
        import onnxruntime as ort
        from onnx_reference import config_from_metadata

        self.cfg = config_from_metadata(onnx.load(path, load_external_data=False))
        opts = ort.SessionOptions()
        opts.log_severity_level = 3  # motion_mean/std are unused by the graph: ORT warns
        opts.intra_op_num_threads = threads
        opts.inter_op_num_threads = 1
        self.session = ort.InferenceSession(path, opts, providers=["CPUExecutionProvider"])
        self.info = {"onnxruntime": ort.__version__, "provider": "CPUExecutionProvider",
                     "intra_op_threads": threads}

    def __call__(self, x_t, timestep, audio, text_tokens, global_embedding):
        import torch

        feeds = {"x_t": x_t.numpy(), "timestep": timestep.numpy(), "audio": audio.numpy(),
                 "text_tokens": text_tokens.numpy(), "global_embedding": global_embedding.numpy()}
        return torch.from_numpy(self.session.run(["x0"], feeds)[0])


def loaded_blas():
    """The BLAS library this process mapped (torch's GEMMs go through it)."""
    with open("/proc/self/maps") as f:
        paths = {line.split()[-1] for line in f if "blas" in line.lower() and "/" in line}
    return sorted(os.path.realpath(p) for p in paths)


def torch_denoiser(path, threads):
    import ctypes

    import torch
    from onnx_reference import load_reference

    torch.set_num_threads(threads)
    model = load_reference(path)
    blas = loaded_blas()
    if any("openblas" in p for p in blas):
        try:
            ctypes.CDLL("libopenblas.so.0").openblas_set_num_threads(threads)
        except OSError:
            pass
    model.info = {"torch": torch.__version__, "threads": torch.get_num_threads(), "blas": blas,
                  "omp_wait_policy": os.environ.get("OMP_WAIT_POLICY")}
    if not any("openblas" in p or "mkl" in p for p in blas):
        print(f"peers: warning: torch's BLAS is {blas}; the reference BLAS runs the paper config "
              "~30x slower than OpenBLAS (tools/install-deps.sh installs libopenblas0-pthread)",
              file=sys.stderr)
    return model


def timed_run(model, utterance, steps, seed=0):
    """Wall seconds of one whole generation: the sampler call (window conditioning, x_T, every
    step, unfold)."""
    from reference_sampler import sample

    t0 = time.perf_counter()
    sample(model, [utterance], [], seed, steps, mode="none")
    return time.perf_counter() - t0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--peer", required=True, choices=["onnxruntime", "pytorch"])
    ap.add_argument("--model", required=True)
    ap.add_argument("--windows", type=int, default=1)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    set_thread_env(args.threads)

    t0 = time.perf_counter()
    model = (OrtDenoiser(args.model, args.threads) if args.peer == "onnxruntime"
             else torch_denoiser(args.model, args.threads))
    load_seconds = time.perf_counter() - t0
    utterance = synthetic_utterance(model.cfg, args.windows, args.seed)
    warmup_seconds = timed_run(model, utterance, 1, args.seed)  # first-call allocations
    reply({"peer": args.peer, "settings": model.info, "windows": args.windows, "frames": utterance.length,
           "load_seconds": load_seconds, "warmup_seconds": warmup_seconds})
    for line in sys.stdin:
        if line.strip():
            steps = int(line)
            reply({"steps": steps, "seconds": timed_run(model, utterance, steps, args.seed)})


def reply(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
