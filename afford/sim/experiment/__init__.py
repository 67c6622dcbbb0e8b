"""The paper's experiment (section V) on a simulated operator in closed loop.

`trials.run_experiment(out_dir, ...)` runs it end to end; docs/experiment.md describes the
operator model, the protocol and the results.
"""
