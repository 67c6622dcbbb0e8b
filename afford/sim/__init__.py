"""Offline runs: replaying operator recordings through the supervisor (`afford simulate`), and the paper's experiment."""
