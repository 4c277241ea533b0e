"""Policy pi_theta(x_r, x_o^d, nu) -> u by deterministic policy gradient through the frozen
forward models (Eqs. 1-2).

Training tuples: robot pose and nu from a random valid data row (they are sampled together, so
the policy sees the robot states and objects the data holds), and a random desired displacement
in the object frame: direction uniform, translation uniform in [0, max_translation], rotation
uniform in [-max_rotation, max_rotation] (both ranges from the data, see pipeline.py).
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import nets
from . import data as D
from .data import SPEED_MAX, VYAW_MAX


def sample_goals(key, n, max_translation, max_rotation):
    k1, k2, k3 = jax.random.split(key, 3)
    a = jax.random.uniform(k1, (n,), minval=-jnp.pi, maxval=jnp.pi)
    r = max_translation * jax.random.uniform(k2, (n,))
    dyaw = jax.random.uniform(k3, (n,), minval=-max_rotation, maxval=max_rotation)
    return jnp.stack([r * jnp.cos(a), r * jnp.sin(a), dyaw], -1)


def random_actions(key, n, k, duration):
    """k uniform actions per row: speed in [0, 0.6], direction uniform, vyaw, duration uniform."""
    k1, k2, k3, k4 = jax.random.split(key, 4)
    sp = SPEED_MAX * jax.random.uniform(k1, (n, k, 1))
    ang = jax.random.uniform(k2, (n, k, 1), minval=-jnp.pi, maxval=jnp.pi)
    vyaw = jax.random.uniform(k3, (n, k, 1), minval=-VYAW_MAX, maxval=VYAW_MAX)
    dur = jax.random.uniform(k4, (n, k, 1), minval=duration[0], maxval=duration[1])
    return jnp.concatenate([sp * jnp.cos(ang), sp * jnp.sin(ang), vyaw, dur], -1), ang


def clip_action(a, duration):
    v = a[..., 0:2]
    sp = jnp.sqrt(jnp.sum(v * v, -1, keepdims=True) + 1e-12)
    v = v * jnp.minimum(1.0, SPEED_MAX / sp)
    return jnp.concatenate([v, jnp.clip(a[..., 2:3], -VYAW_MAX, VYAW_MAX),
                            jnp.clip(a[..., 3:4], duration[0], duration[1])], -1)


def search_best(key, obs, a_pol, fparams, w, k, duration):
    """The best action under Eq. (2) among the policy's own, k uniform random ones, k/2 aimed at
    the object's centre (direction noise 0.3 rad) and k/2 perturbations of the policy's action."""
    n = obs.shape[0]
    k1, k2, k3, k4 = jax.random.split(key, 4)
    uni, _ = random_actions(k1, n, k, duration)
    aim, _ = random_actions(k2, n, k // 2, duration)
    to = -obs[:, None, 0:2]
    ang = jnp.arctan2(to[..., 1], to[..., 0]) + 0.3 * jax.random.normal(k4, (n, k // 2))
    sp = jnp.sqrt(jnp.sum(aim[..., 0:2] ** 2, -1))
    aim = aim.at[..., 0].set(sp * jnp.cos(ang)).at[..., 1].set(sp * jnp.sin(ang))
    sd = jnp.asarray([0.1, 0.1, 0.3, 0.08], jnp.float32)
    loc = clip_action(a_pol[:, None, :] + sd * jax.random.normal(k3, (n, k // 2, 4)), duration)
    cand = jnp.concatenate([a_pol[:, None, :], uni, aim, loc], 1)  # (n, 1 + 2k, 4)
    m = cand.shape[1]
    o = jnp.broadcast_to(obs[:, None, :], (n, m, obs.shape[1]))
    L = nets.expected_distance(fparams, o.reshape(n * m, -1), cand.reshape(n * m, 4), w).reshape(n, m)
    return jax.lax.stop_gradient(jnp.take_along_axis(cand, jnp.argmin(L, 1)[:, None, None], 1)[:, 0])


def sample_tuples(key, xr, nu, n, max_translation, max_rotation):
    """obs (n, 11) from random data rows and random desired displacements."""
    k1, k2 = jax.random.split(key)
    idx = jax.random.randint(k1, (n,), 0, xr.shape[0])
    goal = sample_goals(k2, n, max_translation, max_rotation)
    return jnp.concatenate([nets.pose_features(xr[idx]), goal, nu[idx]], -1)


def train(ds, fparams, cfg, goal_range, weights, key, log=print):
    t0 = time.time()
    xr = jnp.asarray(ds.x_r, jnp.float32)
    nu = jnp.asarray(ds.nu, jnp.float32)
    w = jnp.asarray(weights, jnp.float32)
    mt, mr = goal_range["max_translation_m"], goal_range["max_rotation_rad"]
    k_norm, k_init, k_train, k_eval = jax.random.split(key, 4)
    norm = nets.make_norm(np.asarray(sample_tuples(k_norm, xr, nu, 20000, mt, mr)))
    duration = D.duration_range(ds.meta)
    params = nets.init_policy(k_init, cfg["hidden"], norm, duration)
    dur_param = params["duration"]
    steps, chunk, bs = cfg["steps"], cfg["log_every"], cfg["batch"]
    n_chunks = max(1, steps // chunk)
    sched = optax.cosine_decay_schedule(cfg["lr"], n_chunks * chunk, alpha=0.05)
    opt = optax.adam(sched)
    opt_state = opt.init(params["net"])

    scale = jnp.asarray([SPEED_MAX, SPEED_MAX, VYAW_MAX, duration[1] - duration[0]], jnp.float32)
    n_search, warm = cfg["search_batch"], max(1, int(cfg["search_fraction"] * n_chunks * chunk))
    beta0 = cfg["search_weight"]

    def loss_fn(net, norm, k, xr_a, nu_a, beta):
        k1, k2 = jax.random.split(k)
        obs = sample_tuples(k1, xr_a, nu_a, bs, mt, mr)
        p = {"net": net, "norm": norm, "duration": dur_param}
        a, raw = nets.policy(p, obs, with_raw=True)
        L = jnp.mean(nets.expected_distance(fparams, obs, a, w))
        # keep the raw direction vector near unit length (only its direction is used; a short one
        # makes the normalisation ill-conditioned in float32)
        ring = 1e-3 * jnp.mean(jnp.square(jnp.sqrt(jnp.sum(raw[:, 1:3] ** 2, -1) + 1e-12) - 1.0))
        if beta0 <= 0:
            return L + ring, L
        # search-guided warm start: regress towards the best of K candidate actions (Eq. 2)
        o, ao = obs[:n_search], jax.lax.stop_gradient(a[:n_search])
        best = search_best(k2, o, ao, fparams, w, cfg["search_candidates"], duration)
        reg = jnp.mean(jnp.square((a[:n_search] - best) / scale))
        return L + ring + beta * reg, L

    @jax.jit
    def run_chunk(net, opt_state, norm, k, xr_a, nu_a, step0):
        def step(carry, inp):
            net, st = carry
            kk, t = inp
            beta = beta0 * jnp.maximum(0.0, 1.0 - t / warm)
            (_, l), g = jax.value_and_grad(loss_fn, has_aux=True)(net, norm, kk, xr_a, nu_a, beta)
            upd, st = opt.update(g, st, net)
            return (optax.apply_updates(net, upd), st), l

        ts = step0 + jnp.arange(chunk, dtype=jnp.float32)
        (net, opt_state), ls = jax.lax.scan(step, (net, opt_state), (jax.random.split(k, chunk), ts))
        return net, opt_state, jnp.mean(ls)

    hist = {"step": [], "loss": []}
    net = params["net"]
    for c, kc in enumerate(jax.random.split(k_train, n_chunks)):
        net, opt_state, l = run_chunk(net, opt_state, norm, kc, xr, nu, float(c * chunk))
        hist["step"].append((c + 1) * chunk)
        hist["loss"].append(float(l))
        if c == 0 or (c + 1) % max(1, n_chunks // 5) == 0 or c == n_chunks - 1:
            log(f"  policy step {(c + 1) * chunk:6d}/{n_chunks * chunk}: expected distance {float(l):.5f}")
    params = {"net": net, "norm": norm, "duration": dur_param}
    ev = evaluate(params, fparams, xr, nu, mt, mr, w, k_eval)
    ev["time_s"] = round(time.time() - t0, 2)
    return params, hist, ev


def evaluate(pparams, fparams, xr, nu, mt, mr, w, key, n=8192):
    """Policy against the naive baseline and doing nothing on fresh tuples from the data's
    robot states, and from states just behind the object (0.25 m opposite to the push)."""
    obs = sample_tuples(key, xr, nu, n, mt, mr)
    return compare(pparams, fparams, obs, w)


def behind_states(obs, dist=0.25):
    """Replace the robot pose by one `dist` behind the object, facing the push direction."""
    g = obs[:, 4:6]
    gn = g / jnp.sqrt(jnp.sum(g * g, -1, keepdims=True) + 1e-12)
    pos = -dist * gn
    return jnp.concatenate([pos, gn, obs[:, 4:]], -1)


def compare(pparams, fparams, obs, w):
    duration = tuple(float(v) for v in np.asarray(pparams["duration"]))

    @jax.jit
    def f(obs):
        ap = nets.policy(pparams, obs)
        an = nets.naive_action(obs, duration)
        a0 = jnp.concatenate([jnp.zeros_like(ap[:, :3]), jnp.full_like(ap[:, 3:], 0.05)], -1)
        out = {}
        for name, a in (("policy", ap), ("naive", an), ("still", a0)):
            out[f"{name}_expected_distance"] = jnp.mean(nets.expected_distance(fparams, obs, a, w))
            out[f"{name}_mean_distance_f_mu"] = jnp.mean(nets.mean_distance(fparams, obs, a, w))
        return out

    res = {"data_states": {k: float(v) for k, v in f(obs).items()},
           "behind_states": {k: float(v) for k, v in f(behind_states(obs)).items()}}
    res["tuples"] = int(obs.shape[0])
    return res
