#!/usr/bin/env bash
# Monte Carlo plan simulation: the C++ engine (bench_plan_monte_carlo) against its NumPy
# baseline (bench/plan_simulation_numpy.py) on the same plans, in one run: C++ on one
# thread, NumPy on one core, then C++ on two threads. Prints samples/second side by side
# with the two ratios issue 14 asks for: one core C++ / NumPy (target >= 5) and C++
# two threads / one thread (target >= 1.8). Figures are medians of repetitions; wall-clock
# rates are the headline, CPU-time rates (less sensitive to a shared, busy machine) are
# printed too. Timings are reported, never asserted.
#
# Usage: bash bench/compare_plan_monte_carlo.sh [BUILD_DIR]   (default: build)
# NumPy comes from Debian's /usr/bin/python3 (python3-numpy): a `python3` earlier on
# PATH (pyenv) may have no NumPy.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-build}
[[ $build = /* ]] || build="$root/$build"
bench="$build/bench/bench_plan_monte_carlo"
python=/usr/bin/python3
repetitions=${REPETITIONS:-7}

# glibc's malloc: allocations above its mmap threshold are fresh mappings, zero-filled
# by page faults on first touch, and the threshold adapts as large blocks are freed.
# NumPy's per-chunk temporaries sit right at that edge, which made its rate swing by
# 25% between runs (1.15e6 to 1.57e6 samples/s on retry_if). A fixed 32 MiB threshold
# (glibc's maximum) and trim threshold keep them in the heap: NumPy at its best,
# every run. Set for both sides; the C++ engine's rate does not change with it.
export MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456

[[ -x $bench ]] || { echo "no $bench: build the bench_plan_monte_carlo target" >&2; exit 1; }
"$python" -c 'import numpy' 2>/dev/null ||
  { echo "$python has no NumPy: apt-get install python3-numpy" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bench" --write_plans="$work"

run_cpp() {  # filter, output file
  "$bench" --benchmark_filter="$1" --benchmark_out="$2" --benchmark_out_format=json \
    > /dev/null
}

echo "C++, one thread ..." >&2
run_cpp 'threads:1' "$work/cpp1.json"
for plan in dance retry_if; do
  echo "NumPy $plan, one core ..." >&2
  OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 \
    "$python" "$root/bench/plan_simulation_numpy.py" "$work/$plan.json" \
    --repetitions "$repetitions" > "$work/numpy_$plan.json"
done
echo "C++, two threads ..." >&2
run_cpp 'threads:2' "$work/cpp2.json"

"$python" - "$work" <<'EOF'
import json
import sys

work = sys.argv[1]
SCALE = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def medians(path):
    """plan index -> (samples/s wall, samples/s per CPU second, success) of the medians."""
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    out = {}
    for run in runs:
        if run.get("aggregate_name") != "median":
            continue
        plan = int(run["name"].split("plan:")[1].split("/")[0])
        items = run["items_per_second"]  # over real time (UseRealTime)
        cpu_rate = items * run["real_time"] / run["cpu_time"]  # main thread's CPU time
        out[plan] = (items, cpu_rate, run.get("success"))
    return out


one = medians(f"{work}/cpp1.json")
two = medians(f"{work}/cpp2.json")
print()
print(f"{'plan':10} {'C++ 1 thread':>14} {'NumPy 1 core':>14} {'C++ 2 threads':>14} "
      f"{'C++/NumPy':>10} {'2t/1t':>7}   (samples/second, medians; targets >= 5, >= 1.8)")
rows = []
for index, name in enumerate(["dance", "retry_if"]):
    with open(f"{work}/numpy_{name}.json") as f:
        numpy = json.load(f)
    c1, c1_cpu, s1 = one[index]
    c2, _, _ = two[index]
    n = numpy["samples_per_second"]
    n_cpu = numpy["samples_per_cpu_second"]
    print(f"{name:10} {c1:14.4g} {n:14.4g} {c2:14.4g} {c1 / n:9.2f}x {c2 / c1:6.2f}x")
    rows.append((name, c1_cpu, n_cpu, s1, numpy["result"]["success"]))
print()
print("per CPU second, one core (the C++ thread's CPU time; NumPy's process time):")
for name, c_cpu, n_cpu, s_cpp, s_numpy in rows:
    print(f"{name:10} C++ {c_cpu:10.4g}   NumPy {n_cpu:10.4g}   ratio {c_cpu / n_cpu:5.2f}x"
          f"   P(success): C++ {s_cpp:.4f}, NumPy {s_numpy:.4f}")
EOF
