"""Percepts against ground truth (``evaluate``) and the geometric mode's noise model fitted
from the image mode (``fit_noise``, ``python -m perception.fitting.fit_noise``)."""
