"""Capability of a thruster layout: the forces and currents it holds (DNV-ST-0111 in spirit)."""
