#!/usr/bin/env python3
"""Self-check of the training pipeline (stdlib unittest, no pytest):

    .venv/bin/python train/test_pipeline.py            # everything, about 1.5 minutes on 2 cores
    NUDGE_TEST_SKIP_DETERMINISM=1 .venv/bin/python train/test_pipeline.py   # skip the second run

Everything it writes goes to a temporary folder under /tmp (removed afterwards unless
NUDGE_TEST_KEEP=1).  The data is the MuJoCo fixture of nudge_train/synthetic.py, not `nudge datagen`.
"""

import json
import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from nudge_train import data as D  # noqa: E402
from nudge_train import synthetic  # noqa: E402

TMP = None
DATA = None


def setUpModule():
    global TMP, DATA
    TMP = tempfile.mkdtemp(prefix="nudge_train_test_", dir="/tmp")
    DATA = os.path.join(TMP, "synthetic.npz")
    synthetic.write_npz(DATA, n=3000, seed=7)


def tearDownModule():
    if os.environ.get("NUDGE_TEST_KEEP") != "1":
        shutil.rmtree(TMP, ignore_errors=True)
    else:
        print(f"kept {TMP}")


class Fixture(unittest.TestCase):
    def test_contract(self):
        z = np.load(DATA, allow_pickle=False)
        for k, cols in (("x_r", 3), ("nu", 4), ("u", 4), ("dx_o", 3)):
            self.assertEqual(z[k].dtype, np.float64)
            self.assertEqual(z[k].shape, (3000, cols))
        self.assertEqual(z["valid"].dtype, np.bool_)
        self.assertEqual(z["meta"].shape, ())
        meta = json.loads(z["meta"].item())
        self.assertEqual(meta["samples"], 3000)
        ds = D.load(DATA)
        self.assertGreater(ds.n, 2500)
        self.assertTrue(np.all(np.abs(ds.dx_o[:, 2]) <= math.pi))

    def test_physics(self):
        """A push straight through the object moves it along the push; a push away leaves it."""
        var = synthetic.make_variant([0.05, 0.05, 0.2, 0.4])
        for yaw in (0.0, 1.0, -2.5):  # the object frame must not depend on the object's world yaw
            dx, ok = synthetic.simulate(var, yaw, (-0.15, 0.0, 0.0), (0.4, 0.0, 0.0, 0.5))
            self.assertTrue(ok)
            self.assertGreater(dx[0], 0.05)
            self.assertLess(abs(dx[1]), 0.5 * dx[0])  # a disk on a face drifts sideways a little
            dx, ok = synthetic.simulate(var, yaw, (-0.15, 0.0, 0.0), (-0.4, 0.0, 0.0, 0.5))
            self.assertTrue(ok)
            self.assertLess(np.abs(dx).max(), 1e-3)


class DataErrors(unittest.TestCase):
    def write(self, name, **over):
        z = dict(np.load(DATA, allow_pickle=False))
        z.update(over)
        for k in [k for k, v in over.items() if v is None]:
            del z[k]
        p = os.path.join(TMP, name)
        np.savez(p, **z)
        return p

    def test_rejects(self):
        n = 3000
        cases = {
            "missing.npz": {"dx_o": None},
            "dtype.npz": {"x_r": np.zeros((n, 3), np.float32)},
            "shape.npz": {"u": np.zeros((n, 3))},
            "meta.npz": {"meta": np.array("not json")},
            "valid.npz": {"valid": np.zeros(n, np.int8)},
            "fewvalid.npz": {"valid": np.zeros(n, bool)},
        }
        for name, over in cases.items():
            with self.subTest(name):
                with self.assertRaises(D.DataError) as cm:
                    D.load(self.write(name, **over))
                self.assertIn(name, str(cm.exception))


    def test_round_objects_lose_their_rotation_target(self):
        ds = D.load(DATA)
        ds.nu = ds.nu.copy()
        ds.dx_o = ds.dx_o.copy()
        ds.nu[:10, 1] = ds.nu[:10, 0]  # ten round objects
        ds.nu[10:, 1] = ds.nu[10:, 0] + 0.01
        ds.dx_o[:, 2] = 0.3
        self.assertEqual(D.ignore_round_yaw(ds), 10)
        self.assertTrue(np.all(ds.dx_o[:10, 2] == 0.0))
        self.assertTrue(np.all(ds.dx_o[10:, 2] == 0.3))
        self.assertTrue(any("round objects" in n for n in ds.notes))

    def test_bad_flags_exit_2(self):
        from nudge_train import pipeline

        for argv in (["--distance-weights", "0", "0", "1"], ["--distance-weights", "1", "1", "-0.1"],
                     ["--lambda", "0"]):
            with self.subTest(argv):
                with self.assertRaises(SystemExit) as cm:
                    pipeline.main_argv(["--data", DATA, "--out", os.path.join(TMP, "never")] + argv)
                self.assertEqual(cm.exception.code, 2)
                self.assertFalse(os.path.exists(os.path.join(TMP, "never")))


class Export(unittest.TestCase):
    """Untrained networks: every ONNX graph equals its JAX function, and a broken one is caught."""

    def setUp(self):
        import jax

        from nudge_train import nets

        self.jax, self.nets = jax, nets
        k = jax.random.PRNGKey(3)
        ks = jax.random.split(k, 6)
        rn = lambda kk, c: nets.make_norm(np.asarray(jax.random.normal(kk, (100, c))) * 0.3 + 0.1)  # noqa: E731
        self.fp = nets.init_forward(ks[0], [16, 16], rn(ks[1], 12), rn(ks[2], 3))
        self.fp["mu"][-1]["W"] = self.fp["mu"][-1]["W"] * 100  # make outputs non-trivial
        self.pp = nets.init_policy(ks[3], [16, 16], rn(ks[4], 11))
        self.gp = nets.init_generator(ks[5], 32, 2, 5, rn(ks[1], 7))
        rng = np.random.default_rng(0)
        self.x = rng.normal(size=(64, 12)).astype(np.float32)
        self.obs = rng.normal(size=(64, 11)).astype(np.float32)
        self.z = rng.normal(size=(64, 5)).astype(np.float32)
        self.c = rng.normal(size=(64, 7)).astype(np.float32)

    def test_graphs_match(self):
        from nudge_train import export

        nets = self.nets
        m = export.policy_graph(self.pp)
        self.assertEqual(m.ir_version, 8)
        self.assertEqual(m.opset_import[0].version, 17)
        self.assertLess(export.check(m, lambda obs: nets.policy(self.pp, obs), {"obs": self.obs}), 1e-5)
        self.assertLess(export.check(export.forward_mu_graph(self.fp), lambda x: nets.forward_mu(self.fp, x),
                                     {"x": self.x}), 1e-5)
        self.assertLess(export.check(export.forward_sigma2_graph(self.fp),
                                     lambda x: nets.forward_sigma2(self.fp, x), {"x": self.x}), 1e-5)
        self.assertLess(export.check(export.generator_graph(self.gp, 0.4),
                                     lambda z, cond: nets.generator(self.gp, z, cond, 0.4),
                                     {"z": self.z, "cond": self.c}), 1e-5)

    def test_mismatch_fails_loudly(self):
        from nudge_train import export

        m = export.policy_graph(self.pp)
        wrong = dict(self.pp, net=[dict(layer) for layer in self.pp["net"]])
        wrong["net"][0]["b"] = wrong["net"][0]["b"] + 0.5
        with self.assertRaises(export.ExportError):
            export.check(m, lambda obs: self.nets.policy(wrong, obs), {"obs": self.obs})

    def test_duration_head_spans_the_datas_range(self):
        import jax
        import jax.numpy as jnp

        from nudge_train import data, export

        # the range comes from the data's meta, with the old fixed range for files without one
        self.assertEqual(data.duration_range({"ranges": {"duration": [0.05, 0.9]}}), (0.05, 0.9))
        self.assertEqual(data.duration_range({}), (data.DURATION_MIN, data.DURATION_MAX))
        self.assertEqual(data.duration_range({"ranges": {"duration": [0.9, 0.05]}}), (data.DURATION_MIN, data.DURATION_MAX))
        self.assertEqual(data.duration_range({"ranges": {"duration": [0.5, 0.5]}}), (data.DURATION_MIN, data.DURATION_MAX))
        pp = self.nets.init_policy(jax.random.PRNGKey(4), [16, 16], self.pp["norm"], (0.05, 0.9))
        a = np.asarray(self.nets.policy(pp, jnp.asarray(self.obs * 50)))
        self.assertTrue(np.all((a[:, 3] >= 0.05 - 1e-6) & (a[:, 3] <= 0.9 + 1e-6)))
        self.assertGreater(a[:, 3].max(), 0.6)  # saturated inputs reach past the old 0.6 s
        self.assertLess(export.check(export.policy_graph(pp), lambda obs: self.nets.policy(pp, obs),
                                     {"obs": self.obs * 50}), 1e-5)

    def test_policy_limits_and_start_states(self):
        import jax.numpy as jnp

        from nudge_train import mcmc

        a = np.asarray(self.nets.policy(self.pp, jnp.asarray(self.obs * 50)))
        self.assertTrue(np.all(np.hypot(a[:, 0], a[:, 1]) <= 0.6 + 1e-6))
        self.assertTrue(np.all(np.abs(a[:, 2]) <= 1.4 + 1e-6))
        self.assertTrue(np.all((a[:, 3] >= 0.05 - 1e-6) & (a[:, 3] <= 0.6 + 1e-6)))
        # the chain starts behind the object: push along +y -> robot at (0, -0.25), yaw = pi/2 + offset
        cond = jnp.asarray([[0.0, 0.2, 0.0, 0.05, 0.05, 0.2, 0.4]])
        x0 = np.asarray(mcmc.start_states(cond, 0.25, 0.0))[0]
        np.testing.assert_allclose(x0, [0.0, -0.25, math.pi / 2], atol=1e-6)


class EndToEnd(unittest.TestCase):
    def test_quick_profile(self):
        import onnxruntime as ort

        from nudge_train import pipeline

        out = os.path.join(TMP, "models", "quick")
        model = pipeline.run(DATA, out, profile="quick", seed=1)
        self.assertEqual(model["format"], "nudge-model/1")
        for f in ("generator.onnx", "policy.onnx", "forward_mu.onnx", "forward_sigma2.onnx", "model.json",
                  "loss_forward.png", "loss_policy.png", "loss_gan.png", "samples.png", "train_log.txt"):
            self.assertTrue(os.path.isfile(os.path.join(out, f)), f)
        with open(os.path.join(out, "model.json")) as fh:
            self.assertEqual(json.load(fh)["data"]["sha256"], D.sha256_file(DATA))
        # a data file inside the checkout is named relative to it, one outside as given
        self.assertEqual(pipeline._repo_relative(os.path.join(REPO, "data", "x.npz")), os.path.join("data", "x.npz"))
        self.assertEqual(pipeline._repo_relative("/elsewhere/x.npz"), "x.npz")
        for folder in ("models/gripper", "models/disk", "models/claw", "models/spatula", "tests/fixtures/model_tiny"):
            with open(os.path.join(REPO, folder, "model.json")) as fh:
                self.assertFalse(os.path.isabs(json.load(fh)["data"]["path"]), folder)
        for name, err in model["onnx_check"]["max_error"].items():
            self.assertLess(err, 1e-4, name)
        # the files load in onnxruntime and take any batch size; outputs respect the contract
        for name, spec in model["files"].items():
            sess = ort.InferenceSession(os.path.join(out, spec["file"]), providers=["CPUExecutionProvider"])
            for b in (1, 7):
                feed = {i["name"]: np.random.default_rng(b).normal(size=(b, i["shape"][1])).astype(np.float32) * 0.1
                        for i in spec["inputs"]}
                if "obs" in feed:
                    feed["obs"][:, 7:11] = [0.05, 0.05, 0.2, 0.4]
                res = sess.run(None, feed)[0]
                self.assertEqual(res.shape, (b, spec["outputs"][0]["shape"][1]))
                if name == "generator":
                    np.testing.assert_allclose(np.hypot(res[:, 2], res[:, 3]), 1.0, atol=1e-4)
                    self.assertTrue(np.all(np.abs(res[:, :2]) <= 0.4 + 1e-6))
                if name == "forward_sigma2":
                    self.assertTrue(np.all(res > 0))
        # the learned policy beats pushing straight at the target (expected distance, Eq. 2)
        ev = model["losses"]["policy"]["evaluation"]["data_states"]
        print(f"\n  expected distance (data states): policy {ev['policy_expected_distance']:.5f} "
              f"naive {ev['naive_expected_distance']:.5f}")
        self.assertLess(ev["policy_expected_distance"], ev["naive_expected_distance"])
        self.__class__.first = model

    @unittest.skipIf(os.environ.get("NUDGE_TEST_SKIP_DETERMINISM") == "1", "NUDGE_TEST_SKIP_DETERMINISM=1")
    def test_zz_determinism(self):
        from nudge_train import pipeline

        first = getattr(self.__class__, "first", None)
        if first is None:
            self.skipTest("test_quick_profile did not run")
        again = pipeline.run(DATA, os.path.join(TMP, "models", "again"), profile="quick", seed=1)
        for name in first["files"]:
            self.assertEqual(first["files"][name]["sha256"], again["files"][name]["sha256"], name)


if __name__ == "__main__":
    unittest.main(verbosity=2)
