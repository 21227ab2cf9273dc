"""Figures of the pipeline's results (energy curves, fusion tree); matplotlib is imported lazily."""
