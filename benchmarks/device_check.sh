#!/usr/bin/env bash
# GPU check for a lent device machine, in one run of under 10 minutes (issue: the paper's
# resolution on one GPU): the default test suite, the particles-per-second benchmark in three
# forms (f64 fields and positions; f32 fields with f64 positions; f32 fields with cell
# positions, numerics §7) at 1e5 / 1e6 / 4e6 particles in 2D and 1e6 in 3D, and a timed h065
# flume run at H/dx = 100 (f32 fields, cell positions) as far as its share of time goes.
# Everything lands in $OUT (default runs/device_check): machine.txt, install.log, pytest.log,
# junit.xml, pps_<form>.json (+ .log), h065_h100/ (probes, run.json) + h065_h100.log,
# times.txt.
#
#     OUT=/some/dir bash benchmarks/device_check.sh      (from the repository root)
#
# ARCH=vulkan (or cpu, to try the script itself) changes the backend; SIZES (2D, comma-separated)
# and SIZE3D change the benchmark's sizes, H065_RES the flume run's resolution (at least 22: the
# deck must be thicker than the kernel support), QUICK=1 runs a few tests only. Tried on a CPU:
#     OUT=/tmp/dc ARCH=cpu SIZES=5000,20000 SIZE3D=5000 H065_RES=25 QUICK=1 BUDGET=400 \
#         bash benchmarks/device_check.sh
# The flume run's figures (t reached, steps, particle-steps/s) are in h065_h100/run.json's
# summary, written when the stage's SIGINT stops it.
#
# Such machines have no network. The package runs from the checkout (PYTHONPATH); when its
# dependencies do not import there they are installed from wheels carried in ./wheels, else from
# the package index. The carry limit (64 MiB) holds the taichi wheel (56 MB) and the small pure-
# Python ones (`pip download -d wheels --no-deps taichi==1.7.4 meshio pyyaml`), so numpy, scipy
# and pytest must be on the machine already. Each stage has its own time limit so that a slow one
# cannot eat the others' share; a stage that fails does not stop the rest. Taichi's offline cache
# goes to $OUT/ticache only if TI_CACHE_OUT=1 (it is large); by default it stays on the machine.
set -u
OUT=${OUT:-runs/device_check}
ARCH=${ARCH:-cuda}
mkdir -p "$OUT"
stage() {  # stage NAME SECONDS CMD...: run with a time limit, log the wall time and exit code
    local name=$1 limit=$2 t0 rc
    shift 2
    t0=$(date +%s)
    timeout -s INT -k 10 "$limit" "$@"  # SIGINT: runs checkpoint, pytest reports
    rc=$?
    echo "$name: rc $rc, $(($(date +%s) - t0)) s (limit $limit s)" | tee -a "$OUT/times.txt"
}
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv 2>&1; python -V;
  nproc; } > "$OUT/machine.txt"
export PYTHONPATH=$PWD${PYTHONPATH:+:$PYTHONPATH}
if ! python -c "import taichi, numpy, scipy, meshio, yaml, pytest" 2> /dev/null; then
    if [ -d wheels ]; then
        stage install 240 pip install --no-index --no-deps wheels/*.whl > "$OUT/install.log" 2>&1
    else
        stage install 240 pip install -e ".[dev]" > "$OUT/install.log" 2>&1
    fi
fi
SIZES=${SIZES:-100000,1000000,4000000}
SIZE3D=${SIZE3D:-1000000}
H065_RES=${H065_RES:-100}
BUDGET=${BUDGET:-560}  # s for everything after the install; the machine's call limit is 600
T0=$(date +%s)
left() { echo $((BUDGET - ($(date +%s) - T0))); }
bench() {  # bench FORM PRECISION POSITIONS SIZES LIMIT [CASE]
    local case=${6:-configs/dambreak_buchner.yaml}
    stage "benchmark_$1" "$5" python -m benchmarks.particles_per_second --arch "$ARCH" \
        --precision "$2" --positions "$3" --sizes "$4" --steps 20 --case "$case" \
        --json "$OUT/pps_$1.json" > "$OUT/pps_$1.log" 2>&1
}
# the figures first: the step's speed in each form, then the flume, then the suite with what
# is left
bench f64 f64 f64 "$SIZES" 110
bench f32_cell f32 cell "$SIZES" 110
bench f32_f64pos f32 f64 "${SIZES%%,*}" 45
bench 3d_f32_cell f32 cell "$SIZE3D" 60 configs/hydrostatic_3d.yaml
# the flume for 80 s; SIGINT stops it with a checkpoint and its run.json
stage h065_h100 80 python -m taichi_sph.simulate configs/h065.yaml \
    --arch "$ARCH" --resolution "$H065_RES" --set runtime.precision=f32 \
    --set runtime.positions=cell --out "$OUT/h065_h100" > "$OUT/h065_h100.log" 2>&1
rm -rf "$OUT"/h065_h100/snapshots "$OUT"/h065_h100/checkpoints  # not figures: keep it small
TESTS="tests"
[ "${QUICK:-0}" = 1 ] && TESTS="tests/test_numerics.py"
XDIST=""  # a few of the machine's cores when xdist is there (they share the one GPU)
python -c "import xdist" 2> /dev/null && XDIST="-n 4"
# stopped by SIGINT, pytest reports what ran and still writes the JUnit file
stage pytest "$(left)" python -m pytest --arch "$ARCH" \
    -o addopts="" $XDIST -m "not slow" -q -p no:cacheprovider --junitxml "$OUT/junit.xml" \
    $TESTS > "$OUT/pytest.log" 2>&1
cat "$OUT/times.txt"
