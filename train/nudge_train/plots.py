"""Loss curves and a picture of generator samples (matplotlib, Agg backend)."""

from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def loss_curves(out_dir, hf, hp, hg):
    paths = []
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    ax[0].plot(hf["epoch"], hf["train_mse"], label="train")
    ax[0].plot(hf["epoch"], hf["val_mse"], label="validation")
    ax[0].set(title="f_mu: MSE (normalised units)", xlabel="epoch", yscale="log")
    ax[1].plot(hf["epoch"], hf["train_nll"], label="train")
    ax[1].plot(hf["epoch"], hf["val_nll"], label="validation")
    ax[1].set(title="f_sigma2: Gaussian NLL (normalised units)", xlabel="epoch")
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "loss_forward.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, a = plt.subplots(figsize=(5.5, 3.6))
    a.plot(hp["step"], hp["loss"])
    a.set(title="policy: expected distance, Eq. (2)", xlabel="step", yscale="log")
    a.grid(alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "loss_policy.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    ax[0].plot(hg["step"], hg["d_loss"], label="D")
    ax[0].plot(hg["step"], hg["g_loss"], label="G (non-saturating)")
    ax[0].set(title="GAN losses", xlabel="step")
    ax[1].plot(hg["step"], hg["d_real"], label="D(MCMC sample)")
    ax[1].plot(hg["step"], hg["d_fake"], label="D(G(z))")
    ax[1].set(title="discriminator outputs", xlabel="step", ylim=(0, 1))
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.tight_layout()
    paths.append(os.path.join(out_dir, "loss_gan.png"))
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


def samples(out_dir, panels, max_distance):
    """panels: list of (title, cond (7,), mcmc poses (k,4), generator poses (k,4))."""
    fig, axs = plt.subplots(1, len(panels), figsize=(4 * len(panels), 4.2))
    for a, (title, c, pm, pg) in zip(np.atleast_1d(axs), panels):
        hx, hy = c[3], c[4]
        a.add_patch(plt.Rectangle((-hx, -hy), 2 * hx, 2 * hy, color="0.6"))
        a.add_patch(plt.Circle((0, 0), max_distance, fill=False, ls=":", color="0.5"))
        a.arrow(0, 0, c[0], c[1], width=0.006, color="k", length_includes_head=True)
        for p, col, lab in ((pm, "tab:blue", "MCMC"), (pg, "tab:orange", "generator")):
            a.quiver(p[:, 0], p[:, 1], p[:, 2], p[:, 3], color=col, alpha=0.6, scale=25, width=0.004, label=lab)
        a.set(title=title, xlim=(-0.45, 0.45), ylim=(-0.45, 0.45), aspect="equal")
        a.legend(loc="lower right", fontsize=7)
    fig.tight_layout()
    path = os.path.join(out_dir, "samples.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
