#!/usr/bin/env bash
# Controller<4>::step of this tree beside an earlier commit's, in one session, on the same
# fixture (step_fixture.hpp; IAD_BENCH_BASELINE for the earlier API): instructions per step
# under callgrind (repeatable whatever the load) and ns per step (Google Benchmark, the median
# of runs taken in turn). Usage: benchmarks/core/compare_step.sh [BASE_REF] [BUILD_DIR]
# BASE_REF defaults to e7c01b7, the commit before the safety functions; BUILD_DIR to build.
set -euo pipefail
cd "$(dirname "$0")/../.."
base="${1:-e7c01b7}"
build="${2:-build}"
tmp=$(mktemp -d)
trap 'git worktree remove --force "$tmp/base" > /dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git worktree add -q --detach "$tmp/base" "$base"
cmake -S "$tmp/base" -B "$tmp/base-build" -DCMAKE_BUILD_TYPE=Release -DIAD_BUILD_TESTS=OFF \
  -DIAD_BUILD_BENCHMARKS=OFF -DIAD_BUILD_APPS=OFF > /dev/null
cmake --build "$tmp/base-build" -j"$(nproc)" --target iad_core > /dev/null
cmake --build "$build" -j"$(nproc)" --target iad_core > /dev/null
flags=(-std=c++20 -O3 -DNDEBUG -I/usr/include/eigen3 -Ibenchmarks/core -Itests/support)
for v in base new; do
  if [ "$v" = base ]; then inc=("-I$tmp/base/include" -DIAD_BENCH_BASELINE); lib="$tmp/base-build/src/core/libiad_core.a"
  else inc=(-Iinclude); lib="$build/src/core/libiad_core.a"; fi
  g++ "${flags[@]}" "${inc[@]}" benchmarks/core/step_count.cpp "$lib" -o "$tmp/count-$v"
  g++ "${flags[@]}" "${inc[@]}" benchmarks/core/controller_benchmark.cpp \
    benchmarks/core/jerk_limiter_benchmark.cpp "$lib" -lbenchmark -lpthread -o "$tmp/bench-$v" \
    2> /dev/null || g++ "${flags[@]}" "${inc[@]}" benchmarks/core/controller_benchmark.cpp "$lib" \
    -lbenchmark -lpthread -o "$tmp/bench-$v"
done
instructions() {  # BINARY TYPE N
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$1" "$2" "$3" > /dev/null 2>&1
  callgrind_annotate "$tmp/cg" 2> /dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1 }'
}
echo "instructions per step under callgrind (12000 steps - 2000 steps) / 10000:"
for type in pid ct; do
  for v in base new; do
    a=$(instructions "$tmp/count-$v" "$type" 2000)
    b=$(instructions "$tmp/count-$v" "$type" 12000)
    echo "  $type $v $(( (b - a) / 10000 ))"
  done
done
echo "ns per step (step_benchmark, 5 runs in turn, medians):"
for i in 1 2 3 4 5; do
  for v in base new; do
    "$tmp/bench-$v" --benchmark_filter=step_benchmark --benchmark_min_time=0.3 \
      --benchmark_format=csv 2> /dev/null | awk -F, -v v="$v" '/step_benchmark/ { gsub("\"", "", $1); print v, $1, $4 }'
  done
done | awk '{ k = $1 " " $2; t[k] = t[k] " " $3 } END { for (k in t) print "  " k ":" t[k] }' |
  sort | while read -r v name rest; do
    med=$(echo "$rest" | tr ' ' '\n' | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
    echo "  $v $name median $med ns (runs:$rest)"
  done
