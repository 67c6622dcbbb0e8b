"""Intention classification: which object is the operator's hand heading for?

features (eq. 5 and history), velocity (filter and onset), operator (the simulated
operator), layouts and dataset (simulated and stored trials), models (paper, mincost,
default), trigger (FSM filter, threshold with hysteresis), evaluate, plots, and source
(the run-time IntentSource).
"""
