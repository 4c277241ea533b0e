#!/usr/bin/env python3
"""Train one robot's learned guidance end to end (forward models, policy, MCMC, GAN, ONNX export).

    .venv/bin/python train/train.py --data out/datagen/<robot>.npz --out models/<robot>/ [--quick]
        [--lambda 5e-3] [--seed 0]

See train/README.md. Exit codes: 0 ok, 2 data file breaks the contract, 3 ONNX check failed.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from nudge_train.pipeline import main_argv  # noqa: E402

if __name__ == "__main__":
    sys.exit(main_argv())
