"""Stage 1a: keyframes of demonstrations from frame-energy extrema with an adaptive window."""
