"""Shared by bench/compare.py and bench/peers.py: time a generation at a few step counts, fit
seconds = fixed + per_step · K, and measure directly only the step counts the fit says are
affordable (docs/bench.md, "Peers")."""


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def fit_line(points):
    """Least-squares seconds = fixed + per_step · K over (K, seconds) points (≥ 2 distinct K)."""
    ks = [k for k, _ in points]
    ts = [t for _, t in points]
    mk, mt = sum(ks) / len(ks), sum(ts) / len(ts)
    per_step = sum((k - mk) * (t - mt) for k, t in points) / sum((k - mk) ** 2 for k in ks)
    return mt - per_step * mk, per_step


def fit_then_direct(measure, fit_steps, steps, max_direct_seconds, frames, log=lambda line: None):
    """`measure(step_list)` returns one {"steps", "seconds": [...]} per step count. Returns the
    fit, the runs, and per requested K its FPS, from a direct run when the fit predicts at most
    `max_direct_seconds`, else from the fit."""
    log(f"fit steps {fit_steps}")
    fit_runs = measure(fit_steps)
    fixed, per_step = fit_line([(r["steps"], median(r["seconds"])) for r in fit_runs])
    direct_steps = [k for k in steps if fixed + per_step * k <= max_direct_seconds]
    direct_runs = []
    if direct_steps:
        log(f"direct steps {direct_steps}")
        direct_runs = measure(direct_steps)
    results = []
    for k in steps:
        fitted = fixed + per_step * k
        entry = {"steps": k, "fit_seconds": fitted, "fit_fps": frames / fitted if fitted > 0 else None}
        direct = next((r for r in direct_runs if r["steps"] == k), None)
        if direct:
            t = median(direct["seconds"])
            entry.update(seconds=t, min_seconds=min(direct["seconds"]), max_seconds=max(direct["seconds"]),
                         repeats=len(direct["seconds"]), fps=frames / t, source="direct")
        else:
            entry.update(fps=entry["fit_fps"], source="fit")
        results.append(entry)
    return {"fixed_seconds": fixed, "per_step_seconds": per_step, "fit_runs": fit_runs,
            "direct_runs": direct_runs, "results": results}
