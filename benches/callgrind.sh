#!/bin/sh
# Instruction counts of the thesis mission under callgrind (deterministic,
# unlike wall time): the figures of docs/performance.md.
#
#   benches/callgrind.sh            every figure
#   benches/callgrind.sh run        `shoal run thesis --no-plots`, whole process
#   benches/callgrind.sh loop       that run's step loop with its recorder, a step
#   benches/callgrind.sh sweep      a sweep's run: (21 runs - 2 runs) / 19, one thread
#   benches/callgrind.sh bare       the bare step loop, and with the statistics, a step
#   benches/callgrind.sh fleet      fleet-1000's first 5 s on one thread, a vehicle-step
#
# Needs valgrind (callgrind_annotate comes with it). Builds the release
# binary and the `thesis_loop` example first.
set -eu
cd "$(dirname "$0")/.."
what=${1:-all}
cargo build --release --locked --quiet --bin shoal --example thesis_loop
bin=target/release/shoal
loop=target/release/examples/thesis_loop
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# cg OUT COMMAND...: the command under callgrind, its profile into OUT.
cg() {
    out=$1
    shift
    valgrind --tool=callgrind --callgrind-out-file="$out" "$@" >"$out.log" 2>&1 ||
        { cat "$out.log" >&2; exit 1; }
}
# total PROFILE: instructions of the whole process.
total() {
    callgrind_annotate "$1" 2>/dev/null | awk '/PROGRAM TOTALS/ { gsub(",", "", $1); print $1; exit }'
}
# incl PROFILE FUNCTION: instructions in FUNCTION and what it calls (0 if it
# never ran): the largest of the lines that name it (the others are the
# parts of it inlined from other files).
incl() {
    callgrind_annotate --inclusive=yes --threshold=100 "$1" 2>/dev/null |
        awk -v f=":$2" '{ line = $0; sub(/ \[[^]]*\]$/, "", line) }
            substr(line, length(line) - length(f) + 1) == f {
                gsub(",", "", $1); print $1; found = 1; exit }
            END { if (!found) print 0 }'
}
# steps SUMMARY_JSON: the run's steps.
steps() {
    sed -n 's/^  "steps": \([0-9]*\),$/\1/p' "$1"
}
# vehicles SUMMARY_JSON: the run's vehicle count.
vehicles() {
    awk '/^  "vehicles": \[/ { on = 1; next } on && /^  \]/ { print n; exit } on { n++ }' "$1"
}
# per NUMBER DIVISOR: NUMBER / DIVISOR, to the unit.
per() {
    awk -v a="$1" -v b="$2" 'BEGIN { printf "%.0f", a / b }'
}

if [ "$what" = all ] || [ "$what" = run ]; then
    cg "$tmp/run.out" "$bin" run thesis --no-plots --out "$tmp/run"
    echo "shoal run thesis --no-plots: $(total "$tmp/run.out") instructions"
fi

if [ "$what" = all ] || [ "$what" = loop ]; then
    # --allow-large skips the size estimate's short run before the run, so
    # that the step function's count is the run's alone.
    cg "$tmp/loop.out" "$bin" run thesis --no-plots --allow-large --out "$tmp/loop"
    n=$(steps "$tmp/loop/summary.json")
    step=$(incl "$tmp/loop.out" '<shoal::sim::arena::Arena<M> as shoal::sim::world::Stepper>::step')
    rows=$(incl "$tmp/loop.out" 'shoal::output::csv::trace_rows')
    dets=$(incl "$tmp/loop.out" 'shoal::output::csv::detection_rows')
    echo "step loop with statistics and recorder, CSV formatting left out: $(per $((step - rows - dets)) "$n") a step ($n steps)"
    echo "  the same with the CSV formatting: $(per "$step" "$n") a step"
fi

if [ "$what" = all ] || [ "$what" = fleet ]; then
    RAYON_NUM_THREADS=1 cg "$tmp/fleet.out" "$bin" run fleet-1000 --no-plots \
        --set simulation.duration_s=5 --out "$tmp/fleet"
    n=$(($(steps "$tmp/fleet/summary.json") * $(vehicles "$tmp/fleet/summary.json")))
    step=$(incl "$tmp/fleet.out" '<shoal::sim::arena::Arena<M> as shoal::sim::world::Stepper>::step')
    rows=$(incl "$tmp/fleet.out" 'shoal::output::csv::trace_rows')
    dets=$(incl "$tmp/fleet.out" 'shoal::output::csv::detection_rows')
    fls=$(incl "$tmp/fleet.out" '<shoal::sonar::fls::Fls as shoal::sensor::Sensor>::sense')
    echo "fleet-1000 (5 s, one thread): step loop, CSV formatting left out, $(per $((step - rows - dets)) "$n") a vehicle-step ($n); the FLS pings $(per "$fls" "$n")"
fi

if [ "$what" = all ] || [ "$what" = sweep ]; then
    for k in 2 21; do
        cg "$tmp/sweep$k.out" "$bin" sweep thesis --vary current.north=0:0.3:$k --jobs 1 \
            --no-plots --out "$tmp/sweep$k"
    done
    a=$(total "$tmp/sweep2.out")
    b=$(total "$tmp/sweep21.out")
    echo "a sweep's thesis run (--vary current.north=0:0.3:N, --jobs 1): $(per $((b - a)) 19) instructions"
fi

if [ "$what" = all ] || [ "$what" = bare ]; then
    for m in bare metrics; do
        cg "$tmp/$m.out" "$loop" "$m"
        n=$(sed -n 's/^[a-z]*: \([0-9]*\) steps.*/\1/p' "$tmp/$m.out.log")
        r=$(incl "$tmp/$m.out" 'shoal::sim::world::World::run')
        echo "World::run, $m: $r instructions, $(per "$r" "$n") a step ($n steps)"
    done
fi
