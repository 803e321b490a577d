"""The δ⁺-SPH scheme on particle fields (docs/numerics.md §1-8, 12): the particle store, kernel,
EOS, neighbour search, wall ghosts, free surface, the right-hand side, shifting and RK4."""
