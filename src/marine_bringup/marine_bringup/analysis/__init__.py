"""A run's bag read back: arrays, metrics, the report, figures and the animation; damaged bags
recovered.
"""
