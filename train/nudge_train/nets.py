"""The networks, as pure functions of parameter pytrees (dicts of arrays), in float32.

Every function here has an exact ONNX twin in export.py; the ONNX check compares the two.
Normalisation constants live in the parameter pytrees under "norm" and are not trained.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from .data import DURATION_MAX, DURATION_MIN, SPEED_MAX, VYAW_MAX

LN_EPS = 1e-5
DIR_EPS = 1e-8
VAR_FLOOR = 1e-8
LEAK = 0.2


# ---------------------------------------------------------------- layers

def init_linear(key, n_in, n_out, scale=None):
    scale = np.sqrt(2.0 / n_in) if scale is None else scale
    return {"W": (jax.random.normal(key, (n_in, n_out)) * scale).astype(jnp.float32),
            "b": jnp.zeros((n_out,), jnp.float32)}


def init_mlp(key, sizes, last_scale=None):
    keys = jax.random.split(key, len(sizes) - 1)
    layers = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        last = i == len(sizes) - 2
        layers.append(init_linear(keys[i], a, b, scale=(last_scale if last and last_scale else None)))
    return layers


def linear(p, x):
    return x @ p["W"] + p["b"]


def mlp(layers, x):
    for p in layers[:-1]:
        x = jax.nn.relu(linear(p, x))
    return linear(layers[-1], x)


def layer_norm(p, x):
    m = jnp.mean(x, axis=-1, keepdims=True)
    v = jnp.mean(jnp.square(x - m), axis=-1, keepdims=True)
    return (x - m) / jnp.sqrt(v + LN_EPS) * p["g"] + p["b"]


def normalise(norm, x):
    return (x - norm["mean"]) * norm["inv_std"]


def make_norm(samples: np.ndarray, min_std: float = 1e-6):
    """mean / inverse std per column; a constant column gets std 1 (it is then only shifted)."""
    s = np.asarray(samples, np.float64)
    mean = s.mean(0)
    std = s.std(0)
    std = np.where(std < min_std, 1.0, std)
    return {"mean": jnp.asarray(mean, jnp.float32), "inv_std": jnp.asarray(1.0 / std, jnp.float32)}


# ---------------------------------------------------------------- features

def pose_features(x_r):
    """(x, y, yaw) -> (x, y, cos yaw, sin yaw)."""
    return jnp.stack([x_r[..., 0], x_r[..., 1], jnp.cos(x_r[..., 2]), jnp.sin(x_r[..., 2])], -1)


# ---------------------------------------------------------------- forward models

def init_forward(key, hidden, norm_x, norm_y):
    k1, k2 = jax.random.split(key)
    sizes = [12, *hidden, 3]
    return {"mu": init_mlp(k1, sizes, last_scale=0.01), "s2": init_mlp(k2, sizes, last_scale=0.01),
            "norm_x": norm_x, "norm_y": norm_y}


def forward_normalised(params, x12):
    """Outputs in normalised target units: (mu_n, s2_n)."""
    xn = normalise(params["norm_x"], x12)
    return mlp(params["mu"], xn), jax.nn.softplus(mlp(params["s2"], xn))


def y_std(params):
    return 1.0 / params["norm_y"]["inv_std"]


def forward_mu(params, x12):
    mu_n, _ = forward_normalised(params, x12)
    return mu_n * y_std(params) + params["norm_y"]["mean"]


def forward_sigma2(params, x12):
    xn = normalise(params["norm_x"], x12)
    s = y_std(params)
    return jax.nn.softplus(mlp(params["s2"], xn)) * (s * s) + VAR_FLOOR


# ---------------------------------------------------------------- policy

def init_policy(key, hidden, norm_obs, duration=(DURATION_MIN, DURATION_MAX)):
    """`duration` (lo, hi) s: the range the duration head spans (the data's, `data.duration_range`);
    it is held in the parameters, untrained, so that the exported graph carries it."""
    return {"net": init_mlp(key, [11, *hidden, 5], last_scale=0.1), "norm": norm_obs,
            "duration": jnp.asarray(duration, jnp.float32)}


def policy(params, obs11, with_raw=False):
    """obs (x, y, cos, sin, dx, dy, dyaw, half_x, half_y, mass, friction) -> (vx, vy, vyaw, T)."""
    o = mlp(params["net"], normalise(params["norm"], obs11))
    speed = SPEED_MAX * jax.nn.sigmoid(o[..., 0:1])
    d = o[..., 1:3]
    d = d / jnp.sqrt(jnp.sum(d * d, axis=-1, keepdims=True) + DIR_EPS)
    vyaw = VYAW_MAX * jnp.tanh(o[..., 3:4])
    lo, hi = params["duration"][0], params["duration"][1]
    dur = lo + (hi - lo) * jax.nn.sigmoid(o[..., 4:5])
    a = jnp.concatenate([speed * d, vyaw, dur], -1)
    return (a, o) if with_raw else a


def expected_distance(fparams, obs11, action, weights):
    """Eq. (2): sum_j w_j (sigma2_j + (mu_j - goal_j)^2) under the forward models."""
    x12 = jnp.concatenate([obs11[..., 0:4], obs11[..., 7:11], action], -1)
    mu = forward_mu(fparams, x12)
    s2 = forward_sigma2(fparams, x12)
    goal = obs11[..., 4:7]
    return jnp.sum(weights * (s2 + jnp.square(mu - goal)), -1)


def mean_distance(fparams, obs11, action, weights):
    """sum_j w_j (mu_j - goal_j)^2 under f_mu only."""
    x12 = jnp.concatenate([obs11[..., 0:4], obs11[..., 7:11], action], -1)
    mu = forward_mu(fparams, x12)
    return jnp.sum(weights * jnp.square(mu - obs11[..., 4:7]), -1)


def naive_action(obs11, duration=(DURATION_MIN, DURATION_MAX)):
    """Baseline ("push straight at the target", the paper's simple policy): full speed in a
    straight line from the robot towards the object's target position, no rotation, for as long
    as the robot needs to reach that position (clipped to the duration limits)."""
    to = obs11[..., 4:6] - obs11[..., 0:2]
    dist = jnp.sqrt(jnp.sum(to * to, -1, keepdims=True) + 1e-12)
    v = SPEED_MAX * to / dist
    dur = jnp.clip(dist / SPEED_MAX, duration[0], duration[1])
    return jnp.concatenate([v, jnp.zeros_like(dur), dur], -1)


# ---------------------------------------------------------------- generator / discriminator

def init_generator(key, hidden, n_blocks, latent, norm_cond):
    keys = jax.random.split(key, n_blocks + 2)
    p = {"inp": init_linear(keys[0], latent + 7, hidden), "ln0": {"g": jnp.ones(hidden), "b": jnp.zeros(hidden)},
         "blocks": [], "out": init_linear(keys[-1], hidden, 4, scale=0.01), "norm": norm_cond}
    for i in range(n_blocks):
        p["blocks"].append({"lin": init_linear(keys[1 + i], hidden, hidden, scale=np.sqrt(1.0 / hidden)),
                            "ln": {"g": jnp.ones(hidden), "b": jnp.zeros(hidden)}})
    return p


ROT_SHIFT = 1e-6


def unit_vector(v):
    return v / jnp.sqrt(jnp.sum(v * v, -1, keepdims=True) + DIR_EPS)


def push_frame(cond):
    """(cos, sin) of the desired push direction atan2(dy, dx); (1, 0) when (dx, dy) = 0."""
    dx = cond[..., 0:1] + ROT_SHIFT
    dy = cond[..., 1:2]
    n = jnp.sqrt(dx * dx + dy * dy + 1e-12)
    return dx / n, dy / n


def rotate_pose(pose4, c, s):
    """Rotate (x, y, cos yaw, sin yaw) by the angle whose (cos, sin) is (c, s)."""
    x, y, pc, ps = (pose4[..., i:i + 1] for i in range(4))
    return jnp.concatenate([c * x - s * y, s * x + c * y, c * pc - s * ps, s * pc + c * ps], -1)


def generator(params, z, cond, pos_scale, with_raw=False):
    """(z, cond) -> (x, y, cos yaw, sin yaw) of the robot in the object frame.
    Linear -> LayerNorm -> ReLU, then residual blocks h + ReLU(LN(Linear h)), a linear output and
    tanh; x, y scaled by pos_scale, (cos, sin) normalised to unit length.  (A polar output --
    radius, direction -- was tried: its tanh radius saturated at 0 and the GAN collapsed.)  The network's output is
    a pose in the *push frame* (x axis along the desired displacement (dx, dy)), rotated into the
    object frame as the last step: a reparameterisation that spares the network learning the
    rotation by atan2(dy, dx) (it still sees the whole condition)."""
    h = jnp.concatenate([z, normalise(params["norm"], cond)], -1)
    h = jax.nn.relu(layer_norm(params["ln0"], linear(params["inp"], h)))
    for b in params["blocks"]:
        h = h + jax.nn.relu(layer_norm(b["ln"], linear(b["lin"], h)))
    t = jnp.tanh(linear(params["out"], h))
    xy = pos_scale * t[..., 0:2]
    cs = unit_vector(t[..., 2:4])
    c, s = push_frame(cond)
    pose = rotate_pose(jnp.concatenate([xy, cs], -1), c, s)
    return (pose, t) if with_raw else pose


def init_discriminator(key, hidden, n_layers):
    return init_mlp(key, [4 + 4 + 7, *([hidden] * n_layers), 1])


def discriminator(layers, pose4, cond, cond_n, pos_scale):
    """Logit of "pose4 is an MCMC sample for cond"; sees the pose in the push frame and the object frame."""
    c, s = push_frame(cond)
    pf = rotate_pose(pose4, c, -s)
    x = jnp.concatenate([pf[..., 0:2] / pos_scale, pf[..., 2:4], pose4[..., 0:2] / pos_scale, pose4[..., 2:4],
                         cond_n], -1)
    for p in layers[:-1]:
        x = jax.nn.leaky_relu(linear(p, x), LEAK)
    return linear(layers[-1], x)[..., 0]


def to_numpy(tree):
    return jax.tree_util.tree_map(lambda a: np.asarray(a), tree)
