"""Forward models f_mu and f_sigma2 (Eqs. 3-4), trained under observation noise.

Inputs (12): robot pose in the object frame as (x, y, cos yaw, sin yaw), nu (4), u (4); targets:
the object's rest pose after the action in its initial frame (dx, dy, dyaw).  At every batch,
fresh Gaussian noise is added to the robot pose relative to the object (which is what an error in
the observed object pose does to it) and to nu (absolute on the half-extents, multiplicative on
mass and friction); the targets stay clean.  f_sigma2 thereby learns the spread of outcomes that
the observation noise causes, which is large where a push is unreliable (grazing contacts,
robot barely reaching the object) and small where the object moves with the robot.

Loss: f_mu by mean squared error and f_sigma2 by the Gaussian negative log likelihood with f_mu's
prediction held fixed (stop-gradient).  Both are in target units normalised by the data's
mean/std.  The minimisers are the conditional mean and the conditional variance, i.e. exactly
Eqs. (3) and (4); a joint NLL would down-weight the mean's fit where the variance is large.
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import nets


def add_noise(key, x_r, nu, noise):
    k1, k2, k3, k4, k5 = jax.random.split(key, 5)
    n = x_r.shape[0]
    xr = x_r + jnp.concatenate([noise["pos_m"] * jax.random.normal(k1, (n, 2)),
                                noise["yaw_rad"] * jax.random.normal(k2, (n, 1))], 1)
    half = jnp.maximum(nu[:, 0:2] + noise["half_m"] * jax.random.normal(k3, (n, 2)), 1e-3)
    mass = nu[:, 2:3] * jnp.exp(noise["log_mass"] * jax.random.normal(k4, (n, 1)))
    fric = nu[:, 3:4] * jnp.exp(noise["log_friction"] * jax.random.normal(k5, (n, 1)))
    return xr, jnp.concatenate([half, mass, fric], 1)


def features(x_r, nu, u):
    return jnp.concatenate([nets.pose_features(x_r), nu, u], -1)


def losses(params, x12, y):
    mu_n, s2_n = nets.forward_normalised(params, x12)
    yn = nets.normalise(params["norm_y"], y)
    mse = jnp.mean(jnp.sum(jnp.square(mu_n - yn), -1))
    r2 = jnp.square(jax.lax.stop_gradient(mu_n) - yn)
    nll = jnp.mean(jnp.sum(0.5 * (jnp.log(s2_n + 1e-6) + r2 / (s2_n + 1e-6)), -1))
    return mse, nll


def train(ds, cfg, key, log=print):
    """Returns (params, history dict, final metrics)."""
    t0 = time.time()
    n = ds.n
    k_split, k_norm, k_init, k_train, k_val = jax.random.split(key, 5)
    perm = np.asarray(jax.random.permutation(k_split, n))
    n_val = max(int(round(cfg["val_fraction"] * n)), 1)
    val_idx, tr_idx = perm[:n_val], perm[n_val:]
    f32 = lambda a: jnp.asarray(a, jnp.float32)  # noqa: E731
    xr, nu, u, y = (f32(a) for a in (ds.x_r, ds.nu, ds.u, ds.dx_o))
    noise = cfg["noise"]

    xr_n, nu_n = add_noise(k_norm, xr[tr_idx], nu[tr_idx], noise)
    norm_x = nets.make_norm(np.asarray(features(xr_n, nu_n, u[tr_idx])))
    norm_y = nets.make_norm(ds.dx_o[tr_idx])
    params = nets.init_forward(k_init, cfg["hidden"], norm_x, norm_y)

    bs = min(cfg["batch"], len(tr_idx))
    nb = len(tr_idx) // bs
    epochs = cfg["epochs"]
    sched = optax.cosine_decay_schedule(cfg["lr"], epochs * nb, alpha=0.02)
    opt = optax.adam(sched)
    trainable = lambda p: {"mu": p["mu"], "s2": p["s2"]}  # noqa: E731
    opt_state = opt.init(trainable(params))
    tr = jnp.asarray(tr_idx)

    arrays = (xr, nu, u, y)

    def loss_fn(tp, fixed, arrays, idx, k):
        xr, nu, u, y = arrays
        p = {**fixed, **tp}
        xr_b, nu_b = add_noise(k, xr[idx], nu[idx], noise)
        mse, nll = losses(p, features(xr_b, nu_b, u[idx]), y[idx])
        return mse + nll, (mse, nll)

    @jax.jit
    def epoch(params, opt_state, k, arrays, tr):
        kp, kn = jax.random.split(k)
        order = jax.random.permutation(kp, tr)[: nb * bs].reshape(nb, bs)
        keys = jax.random.split(kn, nb)
        fixed = {"norm_x": params["norm_x"], "norm_y": params["norm_y"]}

        def step(carry, inp):
            tp, st = carry
            idx, kk = inp
            (_, (mse, nll)), g = jax.value_and_grad(loss_fn, has_aux=True)(tp, fixed, arrays, idx, kk)
            upd, st = opt.update(g, st, tp)
            return (optax.apply_updates(tp, upd), st), (mse, nll)

        (tp, opt_state), (mse, nll) = jax.lax.scan(step, (trainable(params), opt_state), (order, keys))
        return {**params, **tp}, opt_state, jnp.mean(mse), jnp.mean(nll)

    vi = jnp.asarray(val_idx)

    @jax.jit
    def evaluate(params, k, arrays, vi):
        xr, nu, u, y = arrays
        xr_b, nu_b = add_noise(k, xr[vi], nu[vi], noise)
        mse, nll = losses(params, features(xr_b, nu_b, u[vi]), y[vi])
        mse_clean, _ = losses(params, features(xr[vi], nu[vi], u[vi]), y[vi])
        return mse, nll, mse_clean

    hist = {"epoch": [], "train_mse": [], "train_nll": [], "val_mse": [], "val_nll": []}
    keys = jax.random.split(k_train, epochs)
    for e in range(epochs):
        params, opt_state, mse, nll = epoch(params, opt_state, keys[e], arrays, tr)
        vm, vn, _ = evaluate(params, k_val, arrays, vi)
        for k_, v in (("epoch", e + 1), ("train_mse", mse), ("train_nll", nll), ("val_mse", vm), ("val_nll", vn)):
            hist[k_].append(float(v))
        if e == 0 or (e + 1) % max(1, epochs // 5) == 0 or e == epochs - 1:
            log(f"  forward epoch {e + 1:3d}/{epochs}: train mse {float(mse):.4f} nll {float(nll):.4f} | "
                f"val mse {float(vm):.4f} nll {float(vn):.4f}")
    vm, vn, vmc = evaluate(params, k_val, arrays, vi)
    # reference: predicting the mean displacement everywhere has normalised mse = 3 (per column 1)
    yv = ds.dx_o[val_idx]
    ref = float(np.sum(np.mean(((yv - np.asarray(norm_y["mean"])) * np.asarray(norm_y["inv_std"])) ** 2, 0)))
    final = {"train_mse_normalised": hist["train_mse"][-1], "train_nll_normalised": hist["train_nll"][-1],
             "val_mse_normalised": float(vm), "val_nll_normalised": float(vn),
             "val_mse_normalised_without_noise": float(vmc), "val_mse_normalised_constant_predictor": ref,
             "train_rows": int(len(tr_idx)), "val_rows": int(n_val), "time_s": round(time.time() - t0, 2)}
    return params, hist, final
