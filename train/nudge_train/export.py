"""ONNX export (opset 17, IR 8) of the trained networks, built node by node from the weights with
`onnx.helper`, with input normalisation and output scaling inside the graphs, and a check of every
file in onnxruntime against the JAX function it came from.
"""

from __future__ import annotations

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

from . import nets
from .data import SPEED_MAX, VYAW_MAX

OPSET = 17
IR_VERSION = 8


class ExportError(RuntimeError):
    pass


class Graph:
    def __init__(self, name):
        self.name = name
        self.nodes, self.inits, self.inputs, self.outputs = [], [], [], []
        self._n = 0

    def _uid(self, base):
        self._n += 1
        return f"{base}_{self._n}"

    def input(self, name, cols):
        self.inputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, ["batch", cols]))
        return name

    def output(self, tensor, name, cols):
        self.nodes.append(helper.make_node("Identity", [tensor], [name], name=self._uid("out")))
        self.outputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, ["batch", cols]))

    def const(self, value, base="c", dtype=np.float32):
        name = self._uid(base)
        self.inits.append(numpy_helper.from_array(np.asarray(value, dtype=dtype), name))
        return name

    def op(self, op_type, inputs, base=None, **attrs):
        out = self._uid(base or op_type.lower())
        self.nodes.append(helper.make_node(op_type, list(inputs), [out], name=self._uid("n_" + op_type), **attrs))
        return out

    # helpers
    def cols(self, x, idx):
        return self.op("Gather", [x, self.const(np.asarray(idx, np.int64), "idx", np.int64)], axis=1)

    def linear(self, p, x):
        return self.op("Add", [self.op("MatMul", [x, self.const(p["W"], "W")]), self.const(p["b"], "b")])

    def mlp(self, layers, x):
        for p in layers[:-1]:
            x = self.op("Relu", [self.linear(p, x)])
        return self.linear(layers[-1], x)

    def normalise(self, norm, x):
        return self.op("Mul", [self.op("Sub", [x, self.const(norm["mean"], "mean")]),
                               self.const(norm["inv_std"], "inv_std")])

    def scale_shift(self, x, scale, shift=None):
        y = self.op("Mul", [x, self.const(np.float32(scale), "s")])
        return self.op("Add", [y, self.const(np.float32(shift), "t")]) if shift is not None else y

    def unit(self, v, eps):
        ss = self.op("ReduceSum", [self.op("Mul", [v, v]), self.const(np.asarray([1], np.int64), "ax", np.int64)],
                     keepdims=1)
        return self.op("Div", [v, self.op("Sqrt", [self.op("Add", [ss, self.const(np.float32(eps), "eps")])])])

    def layer_norm(self, p, x):
        """nets.layer_norm op by op (ReduceMean, Sub, Mul, ReduceMean, Add, Sqrt, Div): onnxruntime's
        fused LayerNormalization computes the variance as E[x^2] - E[x]^2 and differed from JAX by
        up to ~6e-6 after the generator's output normalisation."""
        m = self.op("ReduceMean", [x], axes=[-1], keepdims=1)
        d = self.op("Sub", [x, m])
        v = self.op("ReduceMean", [self.op("Mul", [d, d])], axes=[-1], keepdims=1)
        sd = self.op("Sqrt", [self.op("Add", [v, self.const(np.float32(nets.LN_EPS), "eps")])])
        return self.op("Add", [self.op("Mul", [self.op("Div", [d, sd]), self.const(p["g"], "ln_g")]),
                               self.const(p["b"], "ln_b")])

    def model(self, doc=""):
        g = helper.make_graph(self.nodes, self.name, self.inputs, self.outputs, initializer=self.inits)
        m = helper.make_model(g, opset_imports=[helper.make_opsetid("", OPSET)], producer_name="nudge_train",
                              doc_string=doc)
        m.ir_version = IR_VERSION
        onnx.checker.check_model(m, full_check=True)
        return m


def np_tree(t):
    return nets.to_numpy(t)


def forward_mu_graph(fp):
    fp = np_tree(fp)
    g = Graph("forward_mu")
    x = g.input("x", 12)
    mu_n = g.mlp(fp["mu"], g.normalise(fp["norm_x"], x))
    std = 1.0 / fp["norm_y"]["inv_std"]
    mu = g.op("Add", [g.op("Mul", [mu_n, g.const(std, "ystd")]), g.const(fp["norm_y"]["mean"], "ymean")])
    g.output(mu, "mu", 3)
    return g.model("f_mu: (robot x, y, cos yaw, sin yaw; half_x, half_y, mass, friction; vx, vy, vyaw, T) "
                   "-> expected object rest pose (dx, dy, dyaw) in its initial frame")


def forward_sigma2_graph(fp):
    fp = np_tree(fp)
    g = Graph("forward_sigma2")
    x = g.input("x", 12)
    s = g.op("Softplus", [g.mlp(fp["s2"], g.normalise(fp["norm_x"], x))])
    std = 1.0 / fp["norm_y"]["inv_std"]
    s2 = g.op("Add", [g.op("Mul", [s, g.const(std * std, "yvar")]), g.const(np.float32(nets.VAR_FLOOR), "floor")])
    g.output(s2, "sigma2", 3)
    return g.model("f_sigma2: same input as f_mu -> variance of the object rest pose (dx, dy, dyaw)")


def policy_graph(pp):
    pp = np_tree(pp)
    g = Graph("policy")
    x = g.input("obs", 11)
    o = g.mlp(pp["net"], g.normalise(pp["norm"], x))
    speed = g.scale_shift(g.op("Sigmoid", [g.cols(o, [0])]), SPEED_MAX)
    d = g.unit(g.cols(o, [1, 2]), nets.DIR_EPS)
    v = g.op("Mul", [d, speed])
    vyaw = g.scale_shift(g.op("Tanh", [g.cols(o, [3])]), VYAW_MAX)
    lo, hi = (float(v) for v in pp["duration"])
    dur = g.scale_shift(g.op("Sigmoid", [g.cols(o, [4])]), hi - lo, lo)
    g.output(g.op("Concat", [v, vyaw, dur], axis=1), "action", 4)
    return g.model("policy: (robot x, y, cos yaw, sin yaw; desired dx, dy, dyaw; half_x, half_y, mass, friction) "
                   "in the object frame -> action (vx, vy, vyaw, duration_s), velocity in the object frame")


def generator_graph(gp, pos_scale):
    gp = np_tree(gp)
    g = Graph("generator")
    z = g.input("z", gp["inp"]["W"].shape[0] - 7)
    c = g.input("cond", 7)
    h = g.op("Concat", [z, g.normalise(gp["norm"], c)], axis=1)
    h = g.op("Relu", [g.layer_norm(gp["ln0"], g.linear(gp["inp"], h))])
    for b in gp["blocks"]:
        h = g.op("Add", [h, g.op("Relu", [g.layer_norm(b["ln"], g.linear(b["lin"], h))])])
    t = g.op("Tanh", [g.linear(gp["out"], h)])
    xy = g.scale_shift(g.cols(t, [0, 1]), pos_scale)
    cs = g.unit(g.cols(t, [2, 3]), nets.DIR_EPS)
    # rotate from the push frame into the object frame (nets.push_frame, nets.rotate_pose)
    dx = g.op("Add", [g.cols(c, [0]), g.const(np.float32(nets.ROT_SHIFT), "shift")])
    dy = g.cols(c, [1])
    n = g.op("Sqrt", [g.op("Add", [g.op("Add", [g.op("Mul", [dx, dx]), g.op("Mul", [dy, dy])]),
                                   g.const(np.float32(1e-12), "eps")])])
    rc, rs = g.op("Div", [dx, n]), g.op("Div", [dy, n])
    x, y = g.cols(xy, [0]), g.cols(xy, [1])
    pc, ps = g.cols(cs, [0]), g.cols(cs, [1])
    rot = lambda a, b, sign: g.op("Sub" if sign < 0 else "Add", [g.op("Mul", [rc, a]), g.op("Mul", [rs, b])])  # noqa: E731
    pose = g.op("Concat", [rot(x, y, -1), rot(y, x, +1), rot(pc, ps, -1), rot(ps, pc, +1)], axis=1)
    g.output(pose, "pose", 4)
    return g.model("generator: (z ~ N(0, I); desired dx, dy, dyaw; half_x, half_y, mass, friction) "
                   "-> robot pose (x, y, cos yaw, sin yaw) in the object frame")


def check(model, jax_fn, inputs: dict, tol=1e-4):
    """Run `model` in onnxruntime and compare with jax_fn(**inputs); error = |a-b| / max(1, |b|).
    Raises ExportError when the error exceeds tol or shapes differ. Returns the max error.

    tol 1e-4: both sides compute in float32 and sum in different orders; the 512-wide GAN of
    the claw differs by 1.3e-5 (a generated pose by 4 um), more than the smaller nets' 1e-6."""
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    sess = ort.InferenceSession(model.SerializeToString(), so, providers=["CPUExecutionProvider"])
    out_name = sess.get_outputs()[0].name
    worst = 0.0
    n = next(iter(inputs.values())).shape[0]
    for sl in (slice(0, 1), slice(0, n)):  # batch 1 and the full batch: the batch dim is dynamic
        feed = {k: np.ascontiguousarray(v[sl], np.float32) for k, v in inputs.items()}
        got = sess.run([out_name], feed)[0]
        want = np.asarray(jax_fn(**feed))
        if got.shape != want.shape:
            raise ExportError(f"{model.graph.name}: onnxruntime shape {got.shape} != jax {want.shape}")
        if not np.all(np.isfinite(got)):
            raise ExportError(f"{model.graph.name}: onnxruntime returned non-finite values")
        err = float(np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want))))
        worst = max(worst, err)
    if worst > tol:
        raise ExportError(f"{model.graph.name}: onnxruntime differs from jax by {worst:.3e} > {tol:.0e}")
    return worst
