"""Reading and checking the `nudge datagen` data file (.npz), and the feature layouts.

Data contract (one row per simulated push; all poses in the object's initial body frame):
  x_r   float64 (N,3)  robot pose (x, y, yaw) before the action
  nu    float64 (N,4)  object properties (half_x, half_y, mass_kg, friction)
  u     float64 (N,4)  action (vx, vy, vyaw, duration_s), velocity in the object's initial frame
  dx_o  float64 (N,3)  object rest pose after the action (x, y, yaw), yaw wrapped to [-pi, pi)
  valid bool    (N,)   False for invalid actions (dropped here)
  meta  0-d str array  JSON: robot path, ranges, MuJoCo version, seed, sample count
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field

import numpy as np

NU_NAMES = ("half_x", "half_y", "mass_kg", "friction")
U_NAMES = ("vx", "vy", "vyaw", "duration_s")
FORWARD_INPUT_NAMES = ("robot_x", "robot_y", "robot_cos_yaw", "robot_sin_yaw",
                       "half_x", "half_y", "mass_kg", "friction",
                       "vx", "vy", "vyaw", "duration_s")
POLICY_INPUT_NAMES = ("robot_x", "robot_y", "robot_cos_yaw", "robot_sin_yaw",
                      "desired_dx", "desired_dy", "desired_dyaw",
                      "half_x", "half_y", "mass_kg", "friction")
COND_NAMES = ("desired_dx", "desired_dy", "desired_dyaw", "half_x", "half_y", "mass_kg", "friction")
POSE_NAMES = ("robot_x", "robot_y", "robot_cos_yaw", "robot_sin_yaw")
DISPLACEMENT_NAMES = ("dx", "dy", "dyaw")

# Action limits of the policy (the paper's control limits). The duration range is the data's
# own (`meta.ranges.duration`, `nudge datagen --duration-range`); these two are its default, for
# data that does not record it.
SPEED_MAX = 0.6
VYAW_MAX = 1.4
DURATION_MIN = 0.05
DURATION_MAX = 0.6


def duration_range(meta: dict) -> tuple[float, float]:
    """The push durations the data was drawn from, (lo, hi) s: the policy's duration head spans
    it. `meta.ranges.duration` when the file records it, else (DURATION_MIN, DURATION_MAX)."""
    d = (meta.get("ranges") or {}).get("duration") if isinstance(meta.get("ranges"), dict) else None
    if isinstance(d, list) and len(d) == 2 and all(isinstance(v, (int, float)) for v in d) and 0 < d[0] < d[1]:
        return float(d[0]), float(d[1])
    return DURATION_MIN, DURATION_MAX


class DataError(ValueError):
    """The data file breaks the contract; the message names the file and the rule."""


@dataclass
class Dataset:
    path: str
    sha256: str
    meta: dict
    rows: int
    x_r: np.ndarray  # valid rows only
    nu: np.ndarray
    u: np.ndarray
    dx_o: np.ndarray
    notes: list = field(default_factory=list)

    @property
    def n(self) -> int:
        return self.x_r.shape[0]

    def robot(self, out_dir: str | None = None) -> dict:
        """Robot name and MJCF path from the meta (keys tried: robot_name/robot_path, robot as a
        string path or an object with name/path, mjcf, robot_mjcf); falls back to the output
        folder's name."""
        m = self.meta
        name = m.get("robot_name")
        path = m.get("robot_path") or m.get("robot_mjcf") or m.get("mjcf")
        r = m.get("robot")
        if isinstance(r, dict):
            name = name or r.get("name")
            path = path or r.get("path") or r.get("mjcf")
        elif isinstance(r, str):
            if r.endswith(".xml") or "/" in r:
                path = path or r
            else:
                name = name or r
        if not name and path:
            name = os.path.splitext(os.path.basename(path))[0]
        if not name and out_dir:
            name = os.path.basename(os.path.normpath(out_dir))
        return {"name": name, "path": path}


def sha256_file(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def wrap_angle(a):
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def load(path: str, min_rows: int = 64) -> Dataset:
    """Load and check a data file; invalid rows are dropped. Raises DataError on any breach."""
    if not os.path.isfile(path):
        raise DataError(f"{path}: no such data file")
    try:
        z = np.load(path, allow_pickle=False)
    except Exception as e:  # noqa: BLE001
        raise DataError(f"{path}: not a readable .npz file ({e})") from e
    want = {"x_r": 3, "nu": 4, "u": 4, "dx_o": 3}
    missing = [k for k in list(want) + ["valid", "meta"] if k not in z.files]
    if missing:
        raise DataError(f"{path}: missing arrays {missing} (has {sorted(z.files)})")
    arrays = {}
    n = None
    for k, cols in want.items():
        a = z[k]
        if a.ndim != 2 or a.shape[1] != cols:
            raise DataError(f"{path}: `{k}` must have shape (N,{cols}), has {a.shape}")
        if a.dtype != np.float64:
            raise DataError(f"{path}: `{k}` must be float64, is {a.dtype}")
        if n is None:
            n = a.shape[0]
        elif a.shape[0] != n:
            raise DataError(f"{path}: `{k}` has {a.shape[0]} rows, `x_r` has {n}")
        arrays[k] = a
    valid = z["valid"]
    if valid.dtype != np.bool_ or valid.shape != (n,):
        raise DataError(f"{path}: `valid` must be bool of shape ({n},), is {valid.dtype} {valid.shape}")
    meta_arr = z["meta"]
    if meta_arr.shape != () or meta_arr.dtype.kind not in "US":
        raise DataError(f"{path}: `meta` must be a 0-d string array, is {meta_arr.dtype} {meta_arr.shape}")
    meta_s = meta_arr.item()
    if isinstance(meta_s, bytes):
        meta_s = meta_s.decode("utf-8")
    try:
        meta = json.loads(meta_s)
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: `meta` is not JSON ({e})") from e
    if not isinstance(meta, dict):
        raise DataError(f"{path}: `meta` must be a JSON object")
    notes = []
    finite = np.all(np.isfinite(arrays["x_r"]), 1) & np.all(np.isfinite(arrays["nu"]), 1) \
        & np.all(np.isfinite(arrays["u"]), 1) & np.all(np.isfinite(arrays["dx_o"]), 1)
    bad = valid & ~finite
    if bad.any():
        raise DataError(f"{path}: {int(bad.sum())} rows marked valid hold non-finite values")
    keep = valid
    if keep.sum() < min_rows:
        raise DataError(f"{path}: only {int(keep.sum())} valid rows of {n}; need at least {min_rows}")
    x_r, nu, u, dx = (arrays[k][keep] for k in ("x_r", "nu", "u", "dx_o"))
    if np.any(nu[:, :2] <= 0) or np.any(nu[:, 2] <= 0) or np.any(nu[:, 3] < 0):
        raise DataError(f"{path}: `nu` needs positive half-extents and mass and non-negative friction")
    lim = np.array([SPEED_MAX, SPEED_MAX, VYAW_MAX]) * (1 + 1e-6)
    t_lo, t_hi = duration_range(meta)
    if np.any(np.abs(u[:, :3]) > lim) or np.any(u[:, 3] < t_lo * (1 - 1e-6)) \
            or np.any(u[:, 3] > t_hi * (1 + 1e-6)):
        notes.append(f"some actions lie outside the policy's limits (|v|<=0.6, |vyaw|<=1.4, T in [{t_lo:g},{t_hi:g}])")
    if np.any(np.abs(dx[:, 2]) > np.pi + 1e-9):
        notes.append("dx_o yaw outside [-pi, pi]: wrapped")
        dx = dx.copy()
        dx[:, 2] = wrap_angle(dx[:, 2])
    return Dataset(path=os.path.abspath(path), sha256=sha256_file(path), meta=meta, rows=int(n),
                   x_r=x_r, nu=nu, u=u, dx_o=dx, notes=notes)


def round_rows(ds: Dataset) -> np.ndarray:
    """Rows whose object is round (a cylinder): `nudge datagen` writes a cylinder's radius as both
    half-extents, and draws a box's two half-extents independently, so exact equality marks it."""
    return ds.nu[:, 0] == ds.nu[:, 1]


def ignore_round_yaw(ds: Dataset) -> int:
    """Sets the rotation target of round objects to 0 and returns how many rows that touched.

    A cylinder's yaw is not observable from its shape and does not matter to any goal; what it
    turns by in a push depends on contact details nobody can predict (rolling and torsional
    friction), so it is noise with a spread of about 1 rad. Left in, it becomes f_sigma2's
    largest term: with the yaw weight 0.1 of the distance, its variance outweighs the position
    error of any push, and the policy learns that not pushing is best."""
    r = round_rows(ds)
    if r.any():
        ds.dx_o = ds.dx_o.copy()
        ds.dx_o[r, 2] = 0.0
        ds.notes.append(f"rotation target of {int(r.sum())} rows with round objects (half_x == half_y) set to 0")
    return int(r.sum())


def box_clearance(px, py, hx, hy, xp=np):
    """Distance from the robot origin (object frame) to the object's bounding rectangle; 0 inside."""
    dx = xp.maximum(xp.abs(px) - hx, 0.0)
    dy = xp.maximum(xp.abs(py) - hy, 0.0)
    return xp.sqrt(dx * dx + dy * dy)


def summary(ds: Dataset) -> dict:
    """Ranges the data covers (used for sampling desired displacements, clearance, model.json)."""
    moved = np.hypot(ds.dx_o[:, 0], ds.dx_o[:, 1])
    mv = moved > 1e-3
    clear = box_clearance(ds.x_r[:, 0], ds.x_r[:, 1], ds.nu[:, 0], ds.nu[:, 1])
    dist = np.hypot(ds.x_r[:, 0], ds.x_r[:, 1])
    q = lambda a, p: float(np.quantile(a, p)) if a.size else 0.0  # noqa: E731
    return {
        "rows": ds.rows,
        "valid_rows": ds.n,
        "moved_fraction": float(mv.mean()),
        "nu_ranges": {k: {"min": float(ds.nu[:, i].min()), "max": float(ds.nu[:, i].max())}
                      for i, k in enumerate(NU_NAMES)},
        "u_ranges": {k: {"min": float(ds.u[:, i].min()), "max": float(ds.u[:, i].max())}
                     for i, k in enumerate(U_NAMES)},
        "robot_distance_m": {"min": float(dist.min()), "max": float(dist.max())},
        "robot_clearance_m": {"min": float(clear.min()), "q001": q(clear, 0.001)},
        "displacement_m": {"q50_moved": q(moved[mv], 0.5), "q95_moved": q(moved[mv], 0.95),
                           "max": float(moved.max())},
        "rotation_rad": {"q95_moved": q(np.abs(ds.dx_o[mv, 2]), 0.95),
                         "max": float(np.abs(ds.dx_o[:, 2]).max())},
    }
