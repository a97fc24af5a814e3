"""Command understanding: sentence encoder, datasets, the tuned parser backend, benchmarks."""
