"""Scene model out: the affordance graph, the supervisor by the paper's rules with each state's fixture, the artefacts on disk."""
