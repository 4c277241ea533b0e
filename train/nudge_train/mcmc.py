"""Random-walk Metropolis on the robot pose for p(x_r | x_o^d, nu) ∝ exp(-L_theta(x_r, ...)/T)
(Eq. 5 with lambda = 1/T), one chain per condition, vmapped over chains, steps by lax.scan.

Condition c = (dx, dy, dyaw, half_x, half_y, mass, friction): a desired displacement in the
object frame (sampled like the policy's training goals) and an object from the data.

Sign conventions (all in the object frame, object at the origin):
- the object is to move along g = (dx, dy); the chain starts `start_distance` (0.25 m) *behind*
  the object, at position -0.25 * g/|g|, so a push along +g runs through the object;
- the start yaw is atan2(dy, dx) + yaw_offset.  The paper's files give yaw_offset = pi/2 for the
  authors' robot frame; in nudge's robot frames the pushing side faces +x (the gripper's fingers
  point along +x, mjcf/robots/gripper.xml), where the "facing the push" offset is 0.  Rather than
  hard-code either, `yaw_offset="auto"` evaluates L at the start position for offsets
  {0, pi/2, pi, -pi/2} over all conditions and takes the lowest mean; the choice is recorded.
  (The random walk's 0.5 rad yaw proposals forget the start within a few hundred steps anyway.)
Constraints (a proposal breaking one is rejected): the robot origin farther than `max_distance`
(0.4 m) from the object's origin, or closer to the object's bounding rectangle than the smallest
clearance seen in the data (robot states the data never holds, e.g. inside the object).
"""

from __future__ import annotations

import math
import time

import jax
import jax.numpy as jnp
import numpy as np

from . import nets
from .data import box_clearance


def make_loss(pparams, fparams, weights):
    w = jnp.asarray(weights, jnp.float32)

    def loss(x_r, cond):  # x_r (..., 3), cond (..., 7)
        obs = jnp.concatenate([nets.pose_features(x_r), cond], -1)
        return nets.expected_distance(fparams, obs, nets.policy(pparams, obs), w)

    return loss


def start_states(cond, dist, yaw_offset):
    g = cond[:, 0:2]
    gn = g / jnp.sqrt(jnp.sum(g * g, -1, keepdims=True) + 1e-12)
    yaw = jnp.arctan2(g[:, 1], g[:, 0]) + yaw_offset
    yaw = (yaw + jnp.pi) % (2 * jnp.pi) - jnp.pi
    return jnp.concatenate([-dist * gn, yaw[:, None]], -1)


def run(loss, cond, key, cfg, min_clearance):
    """Returns (samples (C, S, 3), L at the samples (C, S), info dict)."""
    t0 = time.time()
    T = cfg["temperature"]
    sd = jnp.asarray([cfg["proposal_sd_xy"], cfg["proposal_sd_xy"], cfg["proposal_sd_yaw"]], jnp.float32)
    rmax = cfg["max_distance"]

    def ok(x, c):
        d2 = x[..., 0] ** 2 + x[..., 1] ** 2
        clear = box_clearance(x[..., 0], x[..., 1], c[..., 3], c[..., 4], xp=jnp)
        return (d2 <= rmax * rmax) & (clear >= min_clearance)

    offsets = {"0": 0.0, "pi/2": math.pi / 2, "pi": math.pi, "-pi/2": -math.pi / 2}
    yo = cfg["yaw_offset"]
    start_losses = {}
    if yo == "auto":
        lf = jax.jit(lambda c, o: jnp.mean(loss(start_states(c, cfg["start_distance"], o), c)))
        for name, o in offsets.items():
            start_losses[name] = float(lf(cond, o))
        yo_name = min(start_losses, key=start_losses.get)
    else:
        yo_name = str(yo)
        if yo_name not in offsets:
            offsets[yo_name] = float(yo)
    yaw_offset = offsets[yo_name]

    burn, n_s, thin = cfg["burn_in"], cfg["samples_per_chain"], cfg["thin"]

    @jax.jit
    def chains(cond, key):
        x0 = start_states(cond, cfg["start_distance"], yaw_offset)
        valid0 = ok(x0, cond)
        L0 = jnp.where(valid0, loss(x0, cond), jnp.inf)  # an invalid start accepts any valid move

        def step(carry, k):
            x, L, acc = carry
            k1, k2 = jax.random.split(k)
            xp = x + sd * jax.random.normal(k1, x.shape)
            xp = xp.at[:, 2].set((xp[:, 2] + jnp.pi) % (2 * jnp.pi) - jnp.pi)
            Lp = loss(xp, cond)
            logu = jnp.log(jax.random.uniform(k2, L.shape, minval=1e-12))
            a = ok(xp, cond) & (logu < -(Lp - L) / T)
            x = jnp.where(a[:, None], xp, x)
            L = jnp.where(a, Lp, L)
            return (x, L, acc + a), None

        def burn_fn(carry, k):
            return step(carry, k)[0], None

        carry = (x0, L0, jnp.zeros(cond.shape[0], jnp.int32))
        kb, ks = jax.random.split(key)
        carry, _ = jax.lax.scan(burn_fn, carry, jax.random.split(kb, burn))
        burn_acc = carry[2]
        carry = (carry[0], carry[1], jnp.zeros_like(burn_acc))

        def sample_fn(carry, k):
            carry, _ = jax.lax.scan(burn_fn, carry, jax.random.split(k, thin))
            return carry, (carry[0], carry[1])

        carry, (xs, Ls) = jax.lax.scan(sample_fn, carry, jax.random.split(ks, n_s))
        return jnp.swapaxes(xs, 0, 1), jnp.swapaxes(Ls, 0, 1), burn_acc, carry[2], valid0

    xs, Ls, burn_acc, acc, valid0 = chains(cond, key)
    xs, Ls = np.asarray(xs), np.asarray(Ls)
    n_steps = burn + n_s * thin
    info = {"chains": int(cond.shape[0]), "burn_in": burn, "samples_per_chain": n_s, "thin": thin,
            "steps_per_chain": n_steps, "temperature": T, "lambda": 1.0 / T,
            "proposal_sd": [cfg["proposal_sd_xy"], cfg["proposal_sd_xy"], cfg["proposal_sd_yaw"]],
            "start_distance_m": cfg["start_distance"], "max_distance_m": rmax,
            "min_clearance_m": float(min_clearance), "yaw_offset": yo_name,
            "yaw_offset_mean_start_loss": start_losses or None,
            "start_valid_fraction": float(np.mean(np.asarray(valid0))),
            "acceptance_burn_in": float(np.mean(np.asarray(burn_acc)) / max(burn, 1)),
            "acceptance_sampling": float(np.mean(np.asarray(acc)) / max(n_s * thin, 1)),
            "mean_loss_samples": float(np.mean(Ls)),
            "evaluations": int(cond.shape[0] * n_steps),
            "time_s": round(time.time() - t0, 2)}
    info["evaluations_per_s"] = round(info["evaluations"] / max(info["time_s"], 1e-9))
    return xs, Ls, info
