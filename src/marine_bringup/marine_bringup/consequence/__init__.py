"""Online consequence analysis: what the worst single failure would do to the ship now (docs/consequence.md)."""
