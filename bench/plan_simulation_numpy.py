#!/usr/bin/python3
"""NumPy baseline of SimulatePlan (plans/plan_monte_carlo.h): the same plan
simulation, vectorized over samples, on a plan written by
`bench_plan_monte_carlo --write_plans=DIR`.

Per sample, as the C++ engine: p ~ Beta(alpha, beta) once per variable (q for a
condition), (mu, sigma^2) of log duration once per action variable from its
Normal-Inverse-Gamma (sigma^2 = scale / Gamma(shape), mu ~ N(mean, sigma^2 / kappa)) for
successes and, drawn only for the samples that fail the variable, for failures; each
leaf occurrence succeeds with probability p and takes exp(N(mu, sigma^2)) seconds; a
failure ends the innermost retry attempt or the plan; P(success | parameters) is
computed exactly per sample (sequence: product, retry k: 1 - (1 - x)^k, repeat k: x^k,
if: q t + (1 - q) e) for Var[P(success | parameters)]. Then the same summaries:
success, its variance, mean and quantiles of the duration (with the order-statistic
SE), the mean and quantiles of the duration given success, P(done within T),
P(succeeded and done within T), failure shares.

The walk is vectorized over index sets: run(node, idx) returns the samples among idx
that succeed and those that fail. Run with Debian's /usr/bin/python3 (python3-numpy),
single-threaded (OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1; NumPy's generators are
single-threaded anyway). Prints one JSON object.
"""
import argparse
import json
import math
import statistics
import time

import numpy as np


class Simulation:
    def __init__(self, plan, n, rng):
        self.plan = plan
        self.nodes = plan["nodes"]
        self.variables = plan["variables"]
        self.n = n
        self.rng = rng
        self.time = np.zeros(n)
        self.last_failure = np.full(n, -1, dtype=np.int64)
        used = {node["variable"] for node in self.nodes if node["kind"] == "leaf"}
        used |= {node["condition"] for node in self.nodes
                 if node["kind"] == "if" and node["decided"] is None}
        self.p = {}
        self.success_params = {}
        self.failure_mu = {}
        self.failure_sigma = {}
        self.failure_drawn = {}
        for v in sorted(used):
            variable = self.variables[v]
            self.p[v] = rng.beta(variable["alpha"], variable["beta"], n)
            if variable["kind"] == "action":
                self.success_params[v] = self.draw_nig(variable["success"], n)
                self.failure_mu[v] = np.empty(n)
                self.failure_sigma[v] = np.empty(n)
                self.failure_drawn[v] = np.zeros(n, dtype=bool)

    def draw_nig(self, nig, size):
        sigma = np.sqrt(nig["scale"] / self.rng.standard_gamma(nig["shape"], size))
        mu = nig["mean"] + sigma / math.sqrt(nig["kappa"]) * self.rng.standard_normal(size)
        return mu, sigma

    def leaf(self, node_id, v, idx):
        ok = self.rng.random(idx.size) < self.p[v][idx]
        succeeded = idx[ok]
        failed = idx[~ok]
        mu_s, sigma_s = self.success_params[v]
        self.time[succeeded] += np.exp(
            mu_s[succeeded] + sigma_s[succeeded] * self.rng.standard_normal(succeeded.size))
        if failed.size:
            fresh = failed[~self.failure_drawn[v][failed]]
            if fresh.size:
                mu, sigma = self.draw_nig(self.variables[v]["failure"], fresh.size)
                self.failure_mu[v][fresh] = mu
                self.failure_sigma[v][fresh] = sigma
                self.failure_drawn[v][fresh] = True
            self.time[failed] += np.exp(
                self.failure_mu[v][failed]
                + self.failure_sigma[v][failed] * self.rng.standard_normal(failed.size))
            self.last_failure[failed] = node_id
        return succeeded, failed

    def probability(self, node_id):
        """P(success | the parameters) of node_id, for every sample."""
        node = self.nodes[node_id]
        kind = node["kind"]
        children = node["children"]
        if kind == "leaf":
            return self.p[node["variable"]]
        if kind == "sequence":
            result = np.ones(self.n)
            for child in children:
                result = result * self.probability(child)
            return result
        if kind == "choose":
            return self.probability(children[node["chosen"]])
        if kind == "if":
            if node["decided"] is not None:
                return self.probability(children[0 if node["decided"] else 1])
            q = self.p[node["condition"]]
            return q * self.probability(children[0]) + (1 - q) * self.probability(children[1])
        if kind == "retry":
            return 1 - (1 - self.probability(children[0])) ** node["count"]
        if kind == "repeat":
            return self.probability(children[0]) ** node["count"]
        raise ValueError(f"unknown node kind {kind}")

    def run(self, node_id, idx):
        """(succeeded, failed) index arrays among idx."""
        node = self.nodes[node_id]
        kind = node["kind"]
        children = node["children"]
        if idx.size == 0:
            return idx, idx
        if kind == "leaf":
            return self.leaf(node_id, node["variable"], idx)
        if kind == "sequence":
            failures = []
            for child in children:
                idx, failed = self.run(child, idx)
                failures.append(failed)
            return idx, concat(failures)
        if kind == "choose":
            return self.run(children[node["chosen"]], idx)
        if kind == "if":
            if node["decided"] is not None:
                return self.run(children[0 if node["decided"] else 1], idx)
            then = self.rng.random(idx.size) < self.p[node["condition"]][idx]
            ok_then, fail_then = self.run(children[0], idx[then])
            ok_else, fail_else = self.run(children[1], idx[~then])
            return concat([ok_then, ok_else]), concat([fail_then, fail_else])
        if kind == "retry":
            successes = []
            pending = idx
            for _ in range(node["count"]):
                succeeded, pending = self.run(children[0], pending)
                successes.append(succeeded)
            return concat(successes), pending
        if kind == "repeat":
            failures = []
            for _ in range(node["count"]):
                idx, failed = self.run(children[0], idx)
                failures.append(failed)
            return idx, concat(failures)
        raise ValueError(f"unknown node kind {kind}")


def concat(arrays):
    arrays = [a for a in arrays if a.size]
    if not arrays:
        return np.empty(0, dtype=np.int64)
    return arrays[0] if len(arrays) == 1 else np.concatenate(arrays)


def quantiles_with_se(times, quantiles):
    """Quantiles (numpy's linear interpolation) and the order-statistic SE."""
    n = times.size
    ranks = []
    for q in quantiles:
        j = int(round((n - 1) * q))
        k = math.ceil(math.sqrt(n * q * (1 - q)))
        ranks += [max(0, j - k), min(n - 1, j + k)]
    values = np.quantile(times, quantiles)
    part = np.partition(times, ranks)
    return {
        str(q): [float(values[i]), float(part[ranks[2 * i + 1]] - part[ranks[2 * i]]) / 2]
        for i, q in enumerate(quantiles)}


def simulate(plan, samples, seed, chunk, quantiles, deadline):
    rng = np.random.default_rng(seed)
    times = np.empty(samples)
    success = np.zeros(samples, dtype=bool)
    probability = np.empty(samples)
    failures = np.zeros(len(plan["nodes"]), dtype=np.int64)
    for begin in range(0, samples, chunk):
        n = min(chunk, samples - begin)
        sim = Simulation(plan, n, rng)
        all_idx = np.arange(n)
        succeeded, _ = sim.run(plan["root"], all_idx)
        chunk_success = np.zeros(n, dtype=bool)
        chunk_success[succeeded] = True
        success[begin:begin + n] = chunk_success
        probability[begin:begin + n] = sim.probability(plan["root"])
        times[begin:begin + n] = sim.time
        failing = sim.last_failure[~chunk_success]  # the leaf that ended each failed run
        failures += np.bincount(failing, minlength=len(plan["nodes"]))
    n = samples
    p = success.mean()
    result = {
        "success": p,
        "success_se": math.sqrt(p * (1 - p) / n),
        "success_variance": float(probability.var(ddof=1)),
        "duration_mean_s": float(times.mean()),
        "duration_mean_se": float(times.std(ddof=1) / math.sqrt(n)),
        "failure_share": (failures / n).tolist(),
    }
    if deadline is not None:
        within = times <= deadline
        result["within_deadline"] = float(within.mean())
        result["success_within_deadline"] = float((within & success).mean())
    # Quantiles of every run and of the runs that succeeded (the time given success,
    # what SimulatePlan also reports), each with the order-statistic SE.
    result["quantiles"] = quantiles_with_se(times, quantiles)
    successful = times[success]
    result["success_duration_mean_s"] = float(successful.mean()) if successful.size else 0.0
    if successful.size:
        result["success_quantiles"] = quantiles_with_se(successful, quantiles)
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("plan", help="plan JSON from bench_plan_monte_carlo --write_plans")
    parser.add_argument("--samples", type=int, default=1 << 20)
    parser.add_argument("--chunk", type=int, default=1 << 16,
                        help="samples vectorized at once (bounds memory)")
    parser.add_argument("--repetitions", type=int, default=7)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--deadline", type=float, default=10.0)
    args = parser.parse_args()
    with open(args.plan) as f:
        plan = json.load(f)
    seconds = []
    cpu_seconds = []
    result = None
    for repetition in range(args.repetitions):
        start = time.perf_counter()
        cpu_start = time.process_time()
        result = simulate(plan, args.samples, args.seed + repetition, args.chunk,
                          [0.1, 0.5, 0.9], args.deadline)
        cpu_seconds.append(time.process_time() - cpu_start)
        seconds.append(time.perf_counter() - start)
    median = statistics.median(seconds)
    cpu_median = statistics.median(cpu_seconds)
    print(json.dumps({
        "plan": plan["name"],
        "samples": args.samples,
        "chunk": args.chunk,
        "repetitions": args.repetitions,
        "median_seconds": median,
        "samples_per_second": args.samples / median,
        "median_cpu_seconds": cpu_median,
        "samples_per_cpu_second": args.samples / cpu_median,
        "numpy": np.__version__,
        "result": result,
    }))


if __name__ == "__main__":
    main()
