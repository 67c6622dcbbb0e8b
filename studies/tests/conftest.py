"""The studies' tests run from the repository root (`make studies`), as their scripts do."""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[2]
os.chdir(ROOT)
