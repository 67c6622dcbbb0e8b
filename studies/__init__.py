"""Studies of afford, beside the package and not shipped with it: the simulated operator
styles and the leave-one-style-out study, the style oracles, the intent report, the
experiment's sensitivity sweep, the IK solver comparison and the generator of the bundled
kitchen recordings. Each runs from the repository root as `python -m studies.NAME`;
their tests run with `make studies`; what they found is in NOTEBOOK.md.
"""
