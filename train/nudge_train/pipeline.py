"""One training run end to end: data -> forward models -> policy -> MCMC -> GAN -> ONNX + model.json."""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
import platform
import sys
import time

import numpy as np

from . import data as D
from . import profiles

FORMAT = "nudge-model/1"


def _log_to(path):
    f = open(path, "w")

    def log(msg=""):
        print(msg, flush=True)
        f.write(msg + "\n")
        f.flush()

    return log, f


def goal_range(summary, cfg, override_translation=None, override_rotation=None):
    g = cfg["goal"]
    mt = override_translation if override_translation is not None else \
        float(np.clip(summary["displacement_m"]["q95_moved"], 0.02, g["max_translation_cap_m"]))
    mr = override_rotation if override_rotation is not None else \
        float(np.clip(summary["rotation_rad"]["q95_moved"], 0.05, g["max_rotation_cap_rad"]))
    return {"max_translation_m": mt, "max_rotation_rad": mr,
            "sampling": "direction uniform, translation uniform in [0, max_translation_m], "
                        "rotation uniform in [-max_rotation_rad, max_rotation_rad]",
            "source": "95% quantile of the data's object displacements among pushes that moved it "
                      "(> 1 mm), clipped to [0.02, cap]" if override_translation is None else "command line"}


def _repo_relative(path: str) -> str:
    """The data file's path relative to the nudge checkout when it lies inside it, else its file
    name alone: a model.json names its data the same way on every machine (the sha256 beside it
    identifies the file), never by a folder of the machine that trained it."""
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    full = os.path.abspath(path)
    if os.path.commonpath([repo, full]) == repo:
        return os.path.relpath(full, repo)
    return os.path.basename(full)


def run(data_path, out_dir, profile="full", seed=0, temperature=None, max_translation=None,
        max_rotation=None, yaw_offset=None, log=None, distance_weights=None):
    t_start = time.time()
    os.makedirs(out_dir, exist_ok=True)
    own_log = None
    if log is None:
        log, own_log = _log_to(os.path.join(out_dir, "train_log.txt"))
    try:
        return _run(data_path, out_dir, profile, seed, temperature, max_translation, max_rotation,
                    yaw_offset, log, t_start, distance_weights)
    finally:
        if own_log:
            own_log.close()


def _run(data_path, out_dir, profile, seed, temperature, max_translation, max_rotation, yaw_offset, log, t_start,
         distance_weights=None):
    import jax
    import jax.numpy as jnp
    import onnx
    import onnxruntime
    import optax

    from . import export, forward, gan, mcmc, nets, plots, policy

    cfg = profiles.get(profile)
    if temperature is not None:
        if not temperature > 0:
            raise ValueError(f"--lambda (MCMC temperature) must be > 0, got {temperature}")
        cfg["mcmc"]["temperature"] = float(temperature)
    if yaw_offset is not None:
        cfg["mcmc"]["yaw_offset"] = yaw_offset
    if distance_weights is not None:
        if len(distance_weights) != 3 or not all(w >= 0 for w in distance_weights) or not any(w > 0 for w in distance_weights[:2]):
            raise ValueError(f"distance_weights needs three non-negative weights (x, y, yaw), x or y positive; got {distance_weights}")
        cfg["distance_weights"] = [float(w) for w in distance_weights]
    times = {}
    log(f"nudge_train: profile {profile}, seed {seed}, data {data_path}, out {out_dir}")
    t = time.time()
    ds = D.load(data_path)
    if cfg.get("ignore_round_yaw", True):
        D.ignore_round_yaw(ds)
    summ = D.summary(ds)
    for note in ds.notes:
        log(f"  note: {note}")
    robot = ds.robot(out_dir)
    gr = goal_range(summ, cfg, max_translation, max_rotation)
    min_clear = summ["robot_clearance_m"]["q001"]
    log(f"  data: {ds.rows} rows, {ds.n} valid, {summ['moved_fraction']:.1%} moved the object; robot {robot}")
    log(f"  desired displacements: |d| <= {gr['max_translation_m']:.3f} m, |dyaw| <= {gr['max_rotation_rad']:.3f} rad;"
        f" min robot clearance {min_clear:.4f} m")
    times["load_s"] = round(time.time() - t, 2)

    root = jax.random.PRNGKey(seed)
    k_f, k_p, k_m, k_g, k_e, k_x = (jax.random.fold_in(root, i) for i in range(6))
    weights = cfg["distance_weights"]

    log("[1/5] forward models f_mu, f_sigma2")
    fparams, hf, ff = forward.train(ds, cfg["forward"], k_f, log)
    times["forward_s"] = ff["time_s"]

    log("[2/5] policy (deterministic policy gradient through the forward models)")
    pparams, hp, pe = policy.train(ds, fparams, cfg["policy"], gr, weights, k_p, log)
    times["policy_s"] = pe.pop("time_s")
    for where in ("data_states", "behind_states"):
        e = pe[where]
        log(f"  expected distance on {where}: policy {e['policy_expected_distance']:.5f} | naive "
            f"{e['naive_expected_distance']:.5f} | still {e['still_expected_distance']:.5f};  under f_mu only: "
            f"policy {e['policy_mean_distance_f_mu']:.5f} | naive {e['naive_mean_distance_f_mu']:.5f}")

    log("[3/5] MCMC (random-walk Metropolis) on robot states")
    mc = cfg["mcmc"]
    km1, km2, km3 = jax.random.split(k_m, 3)
    xr_all = jnp.asarray(ds.x_r, jnp.float32)
    nu_all = jnp.asarray(ds.nu, jnp.float32)
    goals = policy.sample_goals(km1, mc["chains"], gr["max_translation_m"], gr["max_rotation_rad"])
    nu_c = nu_all[jax.random.randint(km2, (mc["chains"],), 0, ds.n)]
    cond = jnp.concatenate([goals, nu_c], -1)
    loss = mcmc.make_loss(pparams, fparams, weights)
    xs, Ls, mi = mcmc.run(loss, cond, km3, mc, min_clear)
    times["mcmc_s"] = mi["time_s"]
    log(f"  {mi['chains']} chains x {mi['steps_per_chain']} steps in {mi['time_s']} s "
        f"({mi['evaluations_per_s']:.3g} evaluations/s); acceptance {mi['acceptance_sampling']:.3f}; "
        f"start yaw offset {mi['yaw_offset']} (mean start losses {mi['yaw_offset_mean_start_loss']}); "
        f"mean L at samples {mi['mean_loss_samples']:.5f}")

    log("[4/5] conditional GAN on the MCMC samples")
    cond_np = np.asarray(cond)
    n_eval = max(1, int(round(cfg["gan_eval_fraction"] * mc["chains"])))
    n_tr = mc["chains"] - n_eval
    S = xs.shape[1]
    pose_np = np.concatenate([xs[..., 0:2], np.cos(xs[..., 2:3]), np.sin(xs[..., 2:3])], -1)
    real = pose_np[:n_tr].reshape(-1, 4)
    real_c = np.repeat(cond_np[:n_tr], S, 0)
    pos_scale = mc["max_distance"]
    gparams, dparams, hg, gf = gan.train(real, real_c, cfg["gan"], pos_scale, k_g, log)
    ge = gan.evaluate(gparams, loss, cond_np[n_tr:], Ls[n_tr:], pos_scale, mc["max_distance"], min_clear, k_e)
    times["gan_s"] = gf["time_s"]
    log(f"  held-out conditions: mean L generator {ge['mean_loss_generator']:.5f} | MCMC {ge['mean_loss_mcmc']:.5f}"
        f" | uniform disc {ge['mean_loss_uniform_disc']:.5f} | behind object {ge['mean_loss_behind_object']:.5f};"
        f" generator inside constraints {ge['generator_in_constraints_fraction']:.3f}")

    log("[5/5] ONNX export and onnxruntime check")
    t = time.time()
    files, checks = _export(out_dir, fparams, pparams, gparams, pos_scale, summ, gr, k_x, export, nets, jax, jnp)
    times["export_s"] = round(time.time() - t, 2)
    for name, err in checks.items():
        log(f"  {name}: max error vs jax {err:.2e}")

    # pictures
    t = time.time()
    pngs = plots.loss_curves(out_dir, hf, hp, hg)
    pngs.append(_samples_png(out_dir, plots, gparams, cond_np[n_tr:], pose_np[n_tr:], pos_scale, nets, jax))
    times["plots_s"] = round(time.time() - t, 2)
    times["total_s"] = round(time.time() - t_start, 2)

    model = {
        "format": FORMAT,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "robot": robot,
        "data": {"path": _repo_relative(ds.path), "sha256": ds.sha256, "rows": ds.rows, "valid_rows": ds.n,
                 "moved_fraction": summ["moved_fraction"], "meta": ds.meta, "notes": ds.notes},
        "frames": "All poses, displacements and velocities are in the object's current body frame "
                  "(object at the origin, yaw 0). Yaw in radians, lengths in metres, mass in kg, time in s.",
        "files": files,
        "nu_ranges": summ["nu_ranges"],
        "action_limits": {"speed_max_m_s": D.SPEED_MAX, "vx_m_s": [-D.SPEED_MAX, D.SPEED_MAX],
                          "vy_m_s": [-D.SPEED_MAX, D.SPEED_MAX], "vyaw_rad_s": [-D.VYAW_MAX, D.VYAW_MAX],
                          "duration_s": list(D.duration_range(ds.meta))},
        "desired_displacement_range": gr,
        "generator": {"latent_dim": cfg["gan"]["latent"], "z_distribution": "standard normal N(0, I)",
                      "position_range_m": pos_scale,
                      "yaw": "atan2(pose[3], pose[2]); (cos, sin) are unit length"},
        "robot_clearance_min_m": min_clear,
        "distance_weights": weights,
        "mcmc": mi,
        "training": {"profile": profile, "seed": seed, "settings": cfg, "times_s": times,
                     "normalisation": "none inside the MLPs (forward, policy); layer norm in the generator's "
                                      "blocks; inputs standardised with stored mean/std inside every graph"},
        "losses": {"forward": ff, "policy": {"final_expected_distance": hp["loss"][-1],
                                             "evaluation": pe}, "gan": gf, "gan_evaluation": ge},
        "onnx_check": {"onnxruntime_version": onnxruntime.__version__, "opset": export.OPSET,
                       "ir_version": export.IR_VERSION, "tolerance": 1e-5,
                       "error": "max |ort - jax| / max(1, |jax|) over random inputs, batch 1 and 512",
                       "max_error": checks},
        "plots": [os.path.basename(p) for p in pngs],
        "versions": {"python": platform.python_version(), "jax": jax.__version__, "optax": optax.__version__,
                     "onnx": onnx.__version__, "onnxruntime": onnxruntime.__version__, "numpy": np.__version__},
    }
    with open(os.path.join(out_dir, "model.json"), "w") as f:
        json.dump(model, f, indent=2, default=_json_default)
        f.write("\n")
    log(f"done in {times['total_s']} s: {out_dir}/model.json")
    return model


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o))


def _check_inputs(key, summ, gr, jax, n=512):
    rng = np.random.default_rng(np.asarray(jax.random.key_data(key)).astype(np.uint32))
    lo = np.array([summ["nu_ranges"][k]["min"] for k in D.NU_NAMES])
    hi = np.array([summ["nu_ranges"][k]["max"] for k in D.NU_NAMES])
    span = np.maximum(hi - lo, 1e-3)
    nu = rng.uniform(lo - 0.1 * span, hi + 0.1 * span, (n, 4))
    nu = np.maximum(nu, 1e-3)
    yaw = rng.uniform(-np.pi, np.pi, n)
    pose = np.stack([rng.uniform(-0.5, 0.5, n), rng.uniform(-0.5, 0.5, n), np.cos(yaw), np.sin(yaw)], 1)
    u = np.stack([rng.uniform(-0.6, 0.6, n), rng.uniform(-0.6, 0.6, n), rng.uniform(-1.4, 1.4, n),
                  rng.uniform(0.05, 0.6, n)], 1)
    m = gr["max_translation_m"]
    goal = np.stack([rng.uniform(-m, m, n), rng.uniform(-m, m, n),
                     rng.uniform(-gr["max_rotation_rad"], gr["max_rotation_rad"], n)], 1)
    f32 = lambda a: a.astype(np.float32)  # noqa: E731
    return {"x": f32(np.concatenate([pose, nu, u], 1)), "obs": f32(np.concatenate([pose, goal, nu], 1)),
            "z": f32(rng.standard_normal((n, 5))), "cond": f32(np.concatenate([goal, nu], 1))}


def _export(out_dir, fparams, pparams, gparams, pos_scale, summ, gr, key, export, nets, jax, jnp):
    inp = _check_inputs(key, summ, gr, jax)
    latent = gparams["inp"]["W"].shape[0] - 7
    if inp["z"].shape[1] != latent:
        inp["z"] = inp["z"][:, :latent]
    specs = {
        "generator": (export.generator_graph(gparams, pos_scale),
                      jax.jit(lambda z, cond: nets.generator(gparams, z, cond, pos_scale)),
                      {"z": inp["z"], "cond": inp["cond"]},
                      [("z", latent, [f"z{i}" for i in range(latent)]), ("cond", 7, list(D.COND_NAMES))],
                      [("pose", 4, list(D.POSE_NAMES))]),
        "policy": (export.policy_graph(pparams), jax.jit(lambda obs: nets.policy(pparams, obs)),
                   {"obs": inp["obs"]}, [("obs", 11, list(D.POLICY_INPUT_NAMES))],
                   [("action", 4, list(D.U_NAMES))]),
        "forward_mu": (export.forward_mu_graph(fparams), jax.jit(lambda x: nets.forward_mu(fparams, x)),
                       {"x": inp["x"]}, [("x", 12, list(D.FORWARD_INPUT_NAMES))],
                       [("mu", 3, list(D.DISPLACEMENT_NAMES))]),
        "forward_sigma2": (export.forward_sigma2_graph(fparams), jax.jit(lambda x: nets.forward_sigma2(fparams, x)),
                           {"x": inp["x"]}, [("x", 12, list(D.FORWARD_INPUT_NAMES))],
                           [("sigma2", 3, list(D.DISPLACEMENT_NAMES))]),
    }
    files, checks = {}, {}
    for name, (model, fn, feed, ins, outs) in specs.items():  # check all before writing any
        checks[name] = export.check(model, fn, feed)
    for name, (model, fn, feed, ins, outs) in specs.items():
        path = os.path.join(out_dir, f"{name}.onnx")
        blob = model.SerializeToString()
        with open(path, "wb") as f:
            f.write(blob)
        files[name] = {
            "file": f"{name}.onnx", "sha256": hashlib.sha256(blob).hexdigest(),
            "inputs": [{"name": n, "dtype": "float32", "shape": ["batch", c], "columns": cols} for n, c, cols in ins],
            "outputs": [{"name": n, "dtype": "float32", "shape": ["batch", c], "columns": cols} for n, c, cols in outs],
        }
    return files, checks


def _samples_png(out_dir, plots, gparams, cond_eval, pose_eval, pos_scale, nets, jax):
    import jax.numpy as jnp

    panels = []
    ang = np.arctan2(cond_eval[:, 1], cond_eval[:, 0])
    mag = np.hypot(cond_eval[:, 0], cond_eval[:, 1])
    far = mag >= np.quantile(mag, 0.6)  # show conditions with a clear push direction
    for target in (0.0, math.pi / 2, math.pi, -math.pi / 4):
        off = np.abs(np.angle(np.exp(1j * (ang - target)))) + np.where(far, 0.0, 10.0)
        i = int(np.argmin(off))
        c = cond_eval[i]
        z = jax.random.normal(jax.random.PRNGKey(i), (64, gparams["inp"]["W"].shape[0] - 7))
        pg = np.asarray(nets.generator(gparams, z, jnp.tile(jnp.asarray(c, jnp.float32), (64, 1)), pos_scale))
        panels.append((f"d=({c[0]:.2f},{c[1]:.2f},{c[2]:.2f}) m={c[5]:.2f} mu={c[6]:.2f}", c, pose_eval[i], pg))
    return plots.samples(out_dir, panels, pos_scale)


def main_argv(argv=None):
    import argparse

    ap = argparse.ArgumentParser(prog="train.py", description=__doc__)
    ap.add_argument("--data", required=True, help=".npz file written by `nudge datagen`")
    ap.add_argument("--out", required=True, help="output folder, e.g. models/<robot>/")
    ap.add_argument("--quick", action="store_true", help="tiny networks and few steps (CI smoke test)")
    ap.add_argument("--lambda", "--temperature", dest="temperature", type=float, default=None,
                    help="MCMC temperature T of p ∝ exp(-L/T) (so the paper's lambda is 1/T); default 5e-3")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--max-translation", type=float, default=None,
                    help="largest desired object translation (m); default from the data (<= 0.3)")
    ap.add_argument("--max-rotation", type=float, default=None,
                    help="largest desired object rotation (rad); default from the data (<= 0.5)")
    ap.add_argument("--mcmc-yaw-offset", default=None,
                    help="MCMC start yaw = atan2(dy,dx) + offset: auto (default), 0, pi/2, pi, -pi/2 or radians")
    ap.add_argument("--distance-weights", type=float, nargs=3, metavar=("WX", "WY", "WYAW"), default=None,
                    help="weights sigma of the distance d(x_o', x_o^d) in Eq. (2) (default: the profile's, 1 1 0.01; "
                         "the paper's are 1 1 0.1, see train/README.md)")
    a = ap.parse_args(argv)
    w = a.distance_weights
    if w is not None and (not all(math.isfinite(x) and x >= 0 for x in w) or not (w[0] > 0 or w[1] > 0)):
        ap.error(f"--distance-weights needs three finite non-negative weights with WX or WY positive, got {w}")
    if a.temperature is not None and not (math.isfinite(a.temperature) and a.temperature > 0):
        ap.error(f"--lambda must be a positive number, got {a.temperature}")
    yo = a.mcmc_yaw_offset
    if yo is not None and yo not in ("auto", "0", "pi/2", "pi", "-pi/2"):
        yo = float(yo)
    try:
        run(a.data, a.out, "quick" if a.quick else "full", a.seed, a.temperature, a.max_translation,
            a.max_rotation, yo, distance_weights=a.distance_weights)
    except D.DataError as e:
        print(f"train.py: data error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001
        from .export import ExportError

        if isinstance(e, ExportError):
            print(f"train.py: ONNX check failed: {e}", file=sys.stderr)
            return 3
        raise
    return 0
