"""From a validated config to the initial particles: the case builder and the warm start from
another run's water."""
