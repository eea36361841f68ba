"""References for checking the allocator, used by tests and benchmarks only (never by the node)."""
