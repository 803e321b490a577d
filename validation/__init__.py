"""Validation cases: reference data (data/, with source headers) and comparison helpers."""
