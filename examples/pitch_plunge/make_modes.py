"""Write modes.csv of the rigid pitch-and-plunge wing and print its generalised masses and frequencies.

A rigid rectangular wing (chord c = 1 m, semispan s = 2 m, root on the wall) on a mount with a
plunge spring K_h and a pitch spring K_theta about the elastic axis x_ea = 0.4 c; its mass m = 450 kg
has its centre of gravity at x_cg = 0.45 c and the radius of gyration r = 0.5 b about the
elastic axis (b = c / 2; I_theta = m r^2). With the normal displacement w = h - (x - x_ea) theta
(z up, theta nose up) the mass matrix is M = [[m, -S], [-S, I_theta]], S = m (x_cg - x_ea), and
K = diag(K_h, K_theta). The springs are chosen so that the two coupled in-vacuo modes are at
3.4 and 5.2 Hz (solved exactly below), and the modes are scaled to a largest |w| of 1 m on the
wing. Nodes: a 6 x 5 grid over the planform (the infinite plate spline reproduces the linear
shapes exactly).

    python examples/pitch_plunge/make_modes.py     # rewrites modes.csv next to this file
"""

from pathlib import Path

import numpy as np
from scipy.linalg import eigh

CHORD, SEMISPAN = 1.0, 2.0
MASS, X_EA, X_CG, R_GYR = 450.0, 0.40, 0.45, 0.25     # kg, m, m, m (r = 0.5 b)
F_MODES = (3.4, 5.2)                                   # Hz


def springs(m, S, I, f1, f2):
    """(K_h, K_theta) giving the coupled frequencies f1 < f2: a I and b m are the roots of
    t^2 - (w1^2 + w2^2) D t + w1^2 w2^2 D m I = 0, D = m I - S^2 (from det(K - w^2 M) = 0)."""
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    D = m * I - S * S
    P, Q = (w1**2 + w2**2) * D, w1**2 * w2**2 * D * m * I
    t = np.sort(np.roots([1.0, -P, Q]).real)
    return t[0] / I, t[1] / m            # plunge uncoupled below pitch


def model():
    S, I = MASS * (X_CG - X_EA), MASS * R_GYR**2
    kh, kt = springs(MASS, S, I, *F_MODES)
    M = np.array([[MASS, -S], [-S, I]])
    K = np.diag([kh, kt])
    w2, phi = eigh(K, M)
    x, y = np.meshgrid(np.linspace(0.0, CHORD, 6), np.linspace(0.0, SEMISPAN, 5), indexing="ij")
    x, y = x.ravel(), y.ravel()
    wz = phi[0][None, :] - (x[:, None] - X_EA) * phi[1][None, :]          # [node, mode]
    scale = 1.0 / np.max(np.abs(wz), axis=0)
    wz, phi = wz * scale, phi * scale
    mg = np.einsum("ir,ij,jr->r", phi, M, phi)
    return dict(x=x, y=y, wz=wz, f=np.sqrt(w2) / (2 * np.pi), mg=mg, kh=kh, kt=kt, phi=phi)


def main(path: Path) -> dict:
    d = model()
    with path.open("w") as fh:
        fh.write("# rigid pitch-and-plunge wing (make_modes.py): nodes in m, translations per unit modal coordinate\n")
        fh.write("node_id,x,y,z," + ",".join(f"dX_mode{r + 1},dY_mode{r + 1},dZ_mode{r + 1}" for r in range(2)) + "\n")
        for j in range(d["x"].size):
            fh.write(f"{j + 1},{float(d['x'][j])!r},{float(d['y'][j])!r},0.0," +
                     ",".join(f"0.0,0.0,{float(d['wz'][j, r])!r}" for r in range(2)) + "\n")
    return d


if __name__ == "__main__":
    d = main(Path(__file__).with_name("modes.csv"))
    print(f"K_h = {d['kh']:.6g} N/m, K_theta = {d['kt']:.6g} N m/rad")
    print("frequencies_hz:", [round(float(v), 10) for v in d["f"]])
    print("generalized_masses:", [round(float(v), 10) for v in d["mg"]])
    print("(h, theta) of the modes:", d["phi"].T.tolist())
