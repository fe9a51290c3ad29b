"""Linearize the Franka Panda along a trajectory and plot what the linearization says.

Notebook-style: run it top to bottom (``python panda_linearization.py [out_dir]``), or paste
the cells into Jupyter. It needs ``pip install ./python matplotlib`` and writes
``panda_linearization.png`` and ``.svg`` into ``out_dir`` (default: the current directory).
"""

# %% Setup: the Panda URDF from the reference data beside the checkout (../shared/robots).
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np

import dualtrack as dt

repo = Path(__file__).resolve().parents[2]
urdf = repo.parent / "shared" / "robots" / "panda.urdf"
out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
model = dt.Model.from_urdf(str(urdf))
n = model.nv
print(f"{model}: joints {model.joint_names}")

# %% A rest-to-rest quintic from a home pose to a reach pose in T seconds, N samples.
T, N = 2.0, 400
q_start = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.02, 0.02])
q_goal = np.array([1.2, 0.3, -0.6, -1.2, 0.8, 2.2, -0.4, 0.035, 0.035])
t = np.linspace(0.0, T, N)
s = t / T
shape = 10 * s**3 - 15 * s**4 + 6 * s**5
dshape = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
ddshape = (60 * s - 180 * s**2 + 120 * s**3) / T**2
dq = q_goal - q_start
Q = q_start + np.outer(shape, dq)
V = np.outer(dshape, dq)
A = np.outer(ddshape, dq)

# %% The nominal torques and the state-space linearization at every sample, in two batch
# calls: x' = F x + G tau with F = [[0, I], [ddq_dq, ddq_dv]], G = [[0], [M^-1]].
tau = dt.rnea_batch(model, Q, V, A)
ddq_dq, ddq_dv, minv = dt.compute_aba_derivatives_batch(model, Q, V, tau)
F = np.zeros((N, 2 * n, 2 * n))
F[:, :n, n:] = np.eye(n)
F[:, n:, :n] = ddq_dq
F[:, n:, n:] = ddq_dv
G = np.zeros((N, 2 * n, n))
G[:, n:, :] = minv

# %% What to look at: the torques, the fastest open-loop mode (largest |Re lambda(F)|) and
# the conditioning of M along the path.
eig = np.linalg.eigvals(F)
fastest = np.abs(eig.real).max(axis=1)
cond_m = np.linalg.cond(np.linalg.inv(minv))

fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
for i in range(7):  # the arm's joints; the fingers carry almost no torque
    axes[0].plot(t, tau[:, i], label=model.joint_names[i].replace("panda_", ""))
axes[0].set_ylabel("tau [N m]")
axes[0].legend(ncol=4, fontsize=7)
axes[0].set_title("Panda, rest-to-rest quintic: nominal torques and linearization")
axes[1].plot(t, fastest)
axes[1].set_ylabel("max |Re eig(F)| [1/s]")
axes[2].semilogy(t, cond_m)
axes[2].set_ylabel("cond(M)")
axes[2].set_xlabel("t [s]")
for ax in axes:
    ax.grid(True, alpha=0.3)
fig.tight_layout()

out_dir.mkdir(parents=True, exist_ok=True)
for ext in ("png", "svg"):
    path = out_dir / f"panda_linearization.{ext}"
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")

# %% A check worth keeping: G is the exact derivative of the forward dynamics in tau.
data = model.create_data()
k, h = N // 3, 1e-6
e = np.zeros(n)
e[0] = h
fd = (dt.aba(model, data, Q[k], V[k], tau[k] + e) - dt.aba(model, data, Q[k], V[k], tau[k] - e)) / (2 * h)
print(f"max |G[:, 0] - finite difference| at t = {t[k]:.2f} s: {np.abs(G[k, n:, 0] - fd).max():.2e}")
