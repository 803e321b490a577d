#!/usr/bin/env bash
# GPU check for a lent device machine, in one short run: the test suite and the particles-per-
# second benchmark on CUDA, and the dam break at H/dx = 80 with its P1/P2 and front plots.
# Everything lands in $OUT (default runs/device_check): machine.txt, install.log, pytest.log,
# junit.xml, pps_<arch>.json (+ .log), dambreak/ (runs, PNGs, table), times.txt.
#
#     OUT=/some/dir bash benchmarks/device_check.sh      (from the repository root)
#
# ARCH=vulkan (or cpu, to try the script itself) changes the backend.
#
# Such machines have no network. The package runs from the checkout (PYTHONPATH); when its
# dependencies do not import there they are installed from wheels carried in ./wheels, else from
# the package index. The carry limit (64 MiB) holds the taichi wheel (56 MB) and the small pure-
# Python ones (`pip download -d wheels --no-deps taichi==1.7.4 meshio pyyaml`), so numpy, scipy
# and pytest must be on the machine already. Each stage has its own time limit so that a slow one
# cannot eat the others' share; a stage that fails does not stop the rest.
set -u
OUT=${OUT:-runs/device_check}
ARCH=${ARCH:-cuda}
mkdir -p "$OUT"
stage() {  # stage NAME SECONDS CMD...: run with a time limit, log the wall time and exit code
    local name=$1 limit=$2 t0 rc
    shift 2
    t0=$(date +%s)
    timeout "$limit" "$@"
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
# one process (the default two xdist workers share a CPU machine's cores; pytest-xdist may be missing)
stage pytest 360 python -m pytest --arch "$ARCH" -o addopts="" -m "not slow" -q -p no:cacheprovider \
    --junitxml "$OUT/junit.xml" > "$OUT/pytest.log" 2>&1
stage benchmark 120 python -m benchmarks.particles_per_second --arch "$ARCH" \
    --sizes 10000,40000,160000,640000 --json "$OUT/pps_$ARCH.json" > "$OUT/pps_$ARCH.log" 2>&1
stage dambreak 150 python -m validation.dambreak_report --arch "$ARCH" --resolution 80 \
    --out "$OUT/dambreak" > "$OUT/dambreak.log" 2>&1
# snapshots and checkpoints are not figures: keep what comes back small
rm -rf "$OUT"/dambreak/*/snapshots "$OUT"/dambreak/*/checkpoints
cat "$OUT/times.txt"
