"""Conditional GAN (Eqs. 6-7) that mimics the MCMC samples.

G(z, c) -> (x, y, cos yaw, sin yaw), z ~ N(0, I_5), c = (dx, dy, dyaw, half_x, half_y, mass,
friction); D(x_r, c) -> logit.  Losses: the discriminator maximises Eq. (7),
  L_D = -E[log D(x_mcmc, c)] - E[log(1 - D(G(z, c), c))],
and the generator uses the non-saturating form L_G = -E[log D(G(z, c), c)] (the usual
replacement for minimising E[log(1 - D(G))], same fixed point, useful gradients early on).
An R1 penalty (gamma/2 E|grad_x D(x_mcmc)|^2) keeps the discriminator smooth, and the exported
generator is an exponential moving average of the generator's weights (decay `ema`), which damps
the oscillation of GAN training.
"""

from __future__ import annotations

import time

import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import nets


def train(poses, conds, cfg, pos_scale, key, log=print):
    """poses (M, 4) real samples, conds (M, 7) their conditions. Returns (gparams, hist, final)."""
    t0 = time.time()
    k_init_g, k_init_d, k_train = jax.random.split(key, 3)
    norm = nets.make_norm(conds)
    gp = nets.init_generator(k_init_g, cfg["hidden"], cfg["blocks"], cfg["latent"], norm)
    dp = nets.init_discriminator(k_init_d, cfg["d_hidden"], cfg["d_layers"])
    g_train = lambda p: {k: v for k, v in p.items() if k != "norm"}  # noqa: E731
    opt_g = optax.adam(cfg["lr_g"], b1=0.5, b2=0.999)
    opt_d = optax.adam(cfg["lr_d"], b1=0.5, b2=0.999)
    sg, sd = opt_g.init(g_train(gp)), opt_d.init(dp)
    X = jnp.asarray(poses, jnp.float32)
    C = jnp.asarray(conds, jnp.float32)
    bs, latent, gamma, ema = cfg["batch"], cfg["latent"], cfg["r1_gamma"], cfg["ema"]
    unit_w = cfg["yaw_unit_weight"]

    def d_loss(dp, gt, x, c, z):
        cn = nets.normalise(norm, c)
        fake = nets.generator({**gt, "norm": norm}, z, c, pos_scale)
        fake = jax.lax.stop_gradient(fake)
        lr = nets.discriminator(dp, x, c, cn, pos_scale)
        lf = nets.discriminator(dp, fake, c, cn, pos_scale)
        loss = jnp.mean(jax.nn.softplus(-lr)) + jnp.mean(jax.nn.softplus(lf))
        if gamma > 0:
            gx = jax.grad(lambda xx: jnp.sum(nets.discriminator(dp, xx, c, cn, pos_scale)))(x)
            loss = loss + 0.5 * gamma * jnp.mean(jnp.sum(gx * gx, -1))
        return loss, (jnp.mean(jax.nn.sigmoid(lr)), jnp.mean(jax.nn.sigmoid(lf)))

    def g_loss(gt, dp, c, z):
        cn = nets.normalise(norm, c)
        fake, t = nets.generator({**gt, "norm": norm}, z, c, pos_scale, with_raw=True)
        # keep the raw yaw vector near unit length: only its direction is used, and normalising a
        # short vector amplifies float32 rounding (the ONNX check compares to 1e-5)
        ring = jnp.mean(jnp.square(jnp.sqrt(jnp.sum(t[:, 2:4] ** 2, -1) + 1e-12) - 1.0))
        return jnp.mean(jax.nn.softplus(-nets.discriminator(dp, fake, c, cn, pos_scale))) + unit_w * ring

    chunk = cfg["log_every"]
    n_chunks = max(1, cfg["steps"] // chunk)

    @jax.jit
    def run_chunk(gt, ge, dp, sg, sd, k, X, C):
        def step(carry, kk):
            gt, ge, dp, sg, sd = carry
            k1, k2, k3, k4 = jax.random.split(kk, 4)
            idx = jax.random.randint(k1, (bs,), 0, X.shape[0])
            x, c = X[idx], C[idx]
            (ld, (pr, pf)), gd = jax.value_and_grad(d_loss, has_aux=True)(dp, gt, x, c,
                                                                          jax.random.normal(k2, (bs, latent)))
            upd, sd = opt_d.update(gd, sd, dp)
            dp = optax.apply_updates(dp, upd)
            c2 = C[jax.random.randint(k3, (bs,), 0, X.shape[0])]
            lg, gg = jax.value_and_grad(g_loss)(gt, dp, c2, jax.random.normal(k4, (bs, latent)))
            upd, sg = opt_g.update(gg, sg, gt)
            gt = optax.apply_updates(gt, upd)
            ge = jax.tree_util.tree_map(lambda e, p: ema * e + (1.0 - ema) * p, ge, gt)
            return (gt, ge, dp, sg, sd), (ld, lg, pr, pf)

        carry, out = jax.lax.scan(step, (gt, ge, dp, sg, sd), jax.random.split(k, chunk))
        return carry, jax.tree_util.tree_map(jnp.mean, out)

    hist = {"step": [], "d_loss": [], "g_loss": [], "d_real": [], "d_fake": []}
    gt = g_train(gp)
    ge = gt
    for ci, kc in enumerate(jax.random.split(k_train, n_chunks)):
        (gt, ge, dp, sg, sd), (ld, lg, pr, pf) = run_chunk(gt, ge, dp, sg, sd, kc, X, C)
        hist["step"].append((ci + 1) * chunk)
        for k_, v in (("d_loss", ld), ("g_loss", lg), ("d_real", pr), ("d_fake", pf)):
            hist[k_].append(float(v))
        if ci == 0 or (ci + 1) % max(1, n_chunks // 5) == 0 or ci == n_chunks - 1:
            log(f"  gan step {(ci + 1) * chunk:6d}/{n_chunks * chunk}: D {float(ld):.4f} G {float(lg):.4f} "
                f"D(real) {float(pr):.3f} D(fake) {float(pf):.3f}")
    gp = {**(ge if ema > 0 else gt), "norm": norm}
    final = {"d_loss": hist["d_loss"][-1], "g_loss": hist["g_loss"][-1], "d_real": hist["d_real"][-1],
             "d_fake": hist["d_fake"][-1], "real_samples": int(X.shape[0]),
             "time_s": round(time.time() - t0, 2)}
    return gp, dp, hist, final


def evaluate(gp, loss, conds_eval, mcmc_L_eval, pos_scale, max_distance, min_clearance, key, per_cond=16):
    """Mean L_theta at generator samples vs at the MCMC samples, at uniform random states in the
    sampling disc and at the simple "behind the object" state, on held-out conditions."""
    from .data import box_clearance

    C = jnp.asarray(conds_eval, jnp.float32)
    nc = C.shape[0]
    Cr = jnp.repeat(C, per_cond, 0)
    k1, k2, k3 = jax.random.split(key, 3)

    @jax.jit
    def f(Cr, k1, k2, k3):
        z = jax.random.normal(k1, (Cr.shape[0], gp["inp"]["W"].shape[0] - 7))
        pose = nets.generator(gp, z, Cr, pos_scale)
        xr = jnp.stack([pose[:, 0], pose[:, 1], jnp.arctan2(pose[:, 3], pose[:, 2])], -1)
        Lg = loss(xr, Cr)
        r = max_distance * jnp.sqrt(jax.random.uniform(k2, (Cr.shape[0],)))
        a = jax.random.uniform(k3, (Cr.shape[0], 2), minval=-jnp.pi, maxval=jnp.pi)
        xu = jnp.stack([r * jnp.cos(a[:, 0]), r * jnp.sin(a[:, 0]), a[:, 1]], -1)
        Lu = loss(xu, Cr)
        cu = box_clearance(xu[:, 0], xu[:, 1], Cr[:, 3], Cr[:, 4], xp=jnp) >= min_clearance
        g = Cr[:, 0:2] / jnp.sqrt(jnp.sum(Cr[:, 0:2] ** 2, -1, keepdims=True) + 1e-12)
        xb = jnp.concatenate([-0.25 * g, jnp.arctan2(g[:, 1:2], g[:, 0:1])], -1)
        Lb = loss(xb, Cr)
        dist = jnp.sqrt(xr[:, 0] ** 2 + xr[:, 1] ** 2)
        cg = box_clearance(xr[:, 0], xr[:, 1], Cr[:, 3], Cr[:, 4], xp=jnp)
        inside = (dist <= max_distance) & (cg >= min_clearance)
        return (jnp.mean(Lg), jnp.sum(jnp.where(cu, Lu, 0.0)) / jnp.maximum(jnp.sum(cu), 1),
                jnp.mean(Lb), jnp.mean(inside), jnp.mean(dist))

    Lg, Lu, Lb, inside, dist = f(Cr, k1, k2, k3)
    return {"conditions": int(nc), "samples_per_condition": per_cond,
            "mean_loss_generator": float(Lg), "mean_loss_mcmc": float(np.mean(mcmc_L_eval)),
            "mean_loss_uniform_disc": float(Lu), "mean_loss_behind_object": float(Lb),
            "generator_in_constraints_fraction": float(inside), "generator_mean_distance_m": float(dist)}
