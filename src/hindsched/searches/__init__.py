"""High-level searches over contingencies."""
