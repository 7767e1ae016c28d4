"""Low-level schedulers of determinized problems."""
