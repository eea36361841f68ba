"""Scenario and sweep files: parsing, checking, and the runs a sweep makes."""
