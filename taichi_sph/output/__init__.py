"""What a run measures and writes: probes (docs/numerics.md §10), run-directory writers and the
run-directory reader."""
