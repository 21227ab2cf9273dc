"""Evaluation: benchmark suite, reference worlds, metrics, baselines and ablations."""
