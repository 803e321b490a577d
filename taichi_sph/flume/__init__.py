"""The wave flume: paddle motions (docs/numerics.md §9), prescribed wall motions and damping
regions (§6)."""
