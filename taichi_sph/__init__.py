"""taichi_sph: a multiphase delta-plus SPH numerical wave flume in Taichi."""

__version__ = "0.1.0"
