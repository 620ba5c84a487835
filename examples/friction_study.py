"""Friction as a design parameter: which fence surface gives the best feeder?

    python examples/friction_study.py [part.yaml ...]

Solves each part on a friction grid for both models and prints, per model,
the plan length against mu, the critical friction values, and the widest
friction interval one single design covers (the surface tolerance to buy).
"""

import os
import sys

from feederplan import load_part_file
from feederplan.readwrite.sweep_report import sweep_table
from feederplan.studies import sweep

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    parts = argv or [os.path.join(HERE, "..", "configs", "parts", name)
                     for name in ("rectangle.yaml", "l-bracket.yaml")]
    result = sweep([load_part_file(p) for p in parts], mu="0:1.2:0.05", models="both", jobs=1, n_starts=2000)
    print(sweep_table(result))


if __name__ == "__main__":
    main()
