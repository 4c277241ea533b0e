"""Training profiles. `full` uses the paper's network sizes; `quick` is a CI smoke
test (tiny networks, few steps) that must run in well under a minute on 2 CPU cores."""

from __future__ import annotations

import copy

NOISE = {  # observation noise while training the forward models (standard deviations)
    "pos_m": 0.01,  # robot position relative to the object
    "yaw_rad": 0.05,  # robot yaw relative to the object
    "half_m": 0.005,  # object half-extents (absolute)
    "log_mass": 0.2,  # mass, multiplicative: mass * exp(N(0, 0.2^2))
    "log_friction": 0.2,  # friction, multiplicative
}

COMMON = {
    # The paper's weights are (1, 1, 0.1). With MuJoCo's boxes and this gripper they teach the policy
    # not to push: see train/README.md ("Distance weights") for the measurements behind 0.01.
    "distance_weights": [1.0, 1.0, 0.01],
    "goal": {"max_translation_cap_m": 0.3, "max_rotation_cap_rad": 0.5},
    "mcmc": {"temperature": 5e-3, "start_distance": 0.25, "proposal_sd_xy": 0.05, "proposal_sd_yaw": 0.5,
             "max_distance": 0.4, "yaw_offset": "auto"},
    "gan_eval_fraction": 0.1,
    "ignore_round_yaw": True,  # data.ignore_round_yaw: a cylinder's rotation is noise, not a target
}

FULL = {
    # 3 x 256 instead of the paper's 2 x 64: validation MSE 1.46 -> 1.23 (train/README.md)
    "forward": {"hidden": [256, 256, 256], "epochs": 40, "batch": 512, "lr": 2e-3, "val_fraction": 0.1,
                "noise": NOISE},
    "policy": {"hidden": [64, 64], "steps": 6000, "batch": 1024, "lr": 3e-3, "log_every": 100,
               "search_batch": 256, "search_candidates": 32, "search_fraction": 0.6, "search_weight": 0.1},
    "mcmc": {"chains": 16384, "burn_in": 400, "samples_per_chain": 16, "thin": 10},
    "gan": {"latent": 5, "hidden": 512, "blocks": 2, "d_hidden": 256, "d_layers": 3, "steps": 4000,
            "batch": 256, "lr_g": 1e-4, "lr_d": 2e-4, "r1_gamma": 0.01, "ema": 0.999, "yaw_unit_weight": 1.0, "log_every": 100},
}

QUICK = {
    "forward": {"hidden": [32, 32], "epochs": 8, "batch": 256, "lr": 3e-3, "val_fraction": 0.1,
                "noise": NOISE},
    "policy": {"hidden": [32, 32], "steps": 600, "batch": 256, "lr": 3e-3, "log_every": 50,
               "search_batch": 128, "search_candidates": 32, "search_fraction": 0.6, "search_weight": 0.1},
    "mcmc": {"chains": 512, "burn_in": 100, "samples_per_chain": 8, "thin": 4},
    "gan": {"latent": 5, "hidden": 64, "blocks": 2, "d_hidden": 64, "d_layers": 2, "steps": 600,
            "batch": 128, "lr_g": 3e-4, "lr_d": 3e-4, "r1_gamma": 0.01, "ema": 0.99, "yaw_unit_weight": 1.0, "log_every": 50},
}


def get(name: str) -> dict:
    base = {"full": FULL, "quick": QUICK}[name]
    cfg = copy.deepcopy(COMMON)
    for k, v in copy.deepcopy(base).items():
        if isinstance(v, dict) and isinstance(cfg.get(k), dict):
            cfg[k].update(v)
        else:
            cfg[k] = v
    cfg["profile"] = name
    return cfg
