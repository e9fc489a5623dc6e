"""Which Wk value is right for a sampled-data loop (docs/comfort.md).

A quarter car (300/40 kg, 20 kN/m, 1500 N s/m, tyre 180 kN/m) with an
actuator force between body and wheel, full-state LQR at 1 kHz (ZOH), on a
class D road at 20 m/s (cut-off 0.02 cycle/m). Four estimates of the Wk
r.m.s. of the body acceleration:

  truth    the continuous plant with the held force, simulated at 10 kHz,
           the acceleration weighted at 10 kHz;
  linear   the 1 kHz samples of the acceleration read as linear between
           samples (what Weighting::filter assumes);
  held     the same samples read as constant between samples (ZOH);
  augmented  Wk augmented into the plant before the ZOH discretization and
           the loop closed around it (Weighting::state_space connected).

Run: python3 scripts/sampled_data_weighting.py
"""
import numpy as np
import scipy.signal as sg
import control as ct

ms, mu, ks, cs, kt = 300.0, 40.0, 20000.0, 1500.0, 180000.0
A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
              [-ks / ms, ks / ms, -cs / ms, cs / ms],
              [ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu]])
B = np.array([[0, 0], [0, 0], [0, 1 / ms], [kt / mu, -1 / mu]])
C = A[2:3, :].copy()
D = B[2:3, :].copy()
fs, sub = 1000.0, 10
T = 1 / fs
hf = T / sub


def wk():
    pi = np.pi
    f1, f2, f3, f4, q4, f5, q5, f6, q6 = 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91
    w1, w2, w3, w4, w5, w6 = [2 * pi * f for f in (f1, f2, f3, f4, f5, f6)]
    q = 1 / np.sqrt(2)
    num = np.polymul([1.0, 0, 0], [w2 ** 2])
    den = np.polymul([1, w1 / q, w1 ** 2], [1, w2 / q, w2 ** 2])
    num = np.polymul(num, [w4 ** 2 / w3, w4 ** 2])
    den = np.polymul(den, [1, w4 / q4, w4 ** 2])
    num = np.polymul(num, np.array([1, w5 / q5, w5 ** 2]) * w6 ** 2 / w5 ** 2)
    den = np.polymul(den, [1, w6 / q6, w6 ** 2])
    return sg.tf2ss(num, den)


WK = wk()


def weighted(sig, rate, method):
    ad, bd, cd, dd, _ = sg.cont2discrete(WK, 1 / rate, method)
    return sg.dlsim((ad, bd, cd, dd, 1 / rate), sig)[1][:, 0]


# LQR on the ZOH plant: body acceleration, travel, force
Ad, Bd, _, _, _ = sg.cont2discrete((A, B, C, D), T, "zoh")
Cq = np.vstack([C, [[1, -1, 0, 0]]])
Dq = np.vstack([D, [[0, 0]]])
Q = np.diag([1.0, 1e4])
R = np.array([[1e-7]])
K, _, _ = ct.dlqr(Ad, Bd[:, 1:2], Cq.T @ Q @ Cq, R + Dq[:, 1:2].T @ Q @ Dq[:, 1:2],
                  Cq.T @ Q @ Dq[:, 1:2])

# the road: exact OU samples at 10 kHz
V, nc, gd, n0 = 20.0, 0.02, 1024e-6, 0.1
c = nc * V
var = np.pi * gd * n0 ** 2 / (2 * nc)
dur, skip = 200.0, 20.0
n_fine = int(dur / hf)
rng = np.random.default_rng(1)
phi = np.exp(-2 * np.pi * c * hf)
w = sg.lfilter([1], [1, -phi], rng.standard_normal(n_fine) * np.sqrt(var * (1 - phi ** 2)))

Af, Bf, _, _, _ = sg.cont2discrete((A, B, C, D), hf, "zoh")
x = np.zeros(4)
u = 0.0
acc_fine = np.empty(n_fine)
acc_samples = []
for i in range(n_fine):
    if i % sub == 0:
        u = -(K @ x)[0]
        acc_samples.append((C @ x)[0] + D[0, 0] * w[i] + D[0, 1] * u)
    acc_fine[i] = (C @ x)[0] + D[0, 0] * w[i] + D[0, 1] * u
    x = Af @ x + Bf[:, 0] * w[i] + Bf[:, 1] * u
acc_samples = np.array(acc_samples)

# Wk augmented: [x; xw]' = [A 0; Bw C Aw] + [B; Bw D] [w u], discretized by ZOH
aw, bw, cw, dw = WK
n, nw = 4, aw.shape[0]
Aa = np.block([[A, np.zeros((n, nw))], [bw @ C, aw]])
Ba = np.vstack([B, bw @ D])
Ca = np.hstack([np.zeros((1, n)), cw])
Ada, Bda, _, _, _ = sg.cont2discrete((Aa, Ba, Ca, np.zeros((1, 2))), T, "zoh")
Ka = np.hstack([K, np.zeros((1, nw))])
xa = np.zeros(n + nw)
aug = np.empty(len(acc_samples))
for k in range(len(acc_samples)):
    uk = -(Ka @ xa)[0]
    aug[k] = (Ca @ xa)[0]
    xa = Ada @ xa + Bda[:, 0] * w[k * sub] + Bda[:, 1] * uk

rms = lambda y, rate: np.sqrt(np.mean(y[int(skip * rate):] ** 2))
truth = rms(weighted(acc_fine, 1 / hf, "foh"), 1 / hf)
print(f"truth (10 kHz)        {truth:.4f} m/s^2")
for name, value in [
    ("linear between samples", rms(weighted(acc_samples, fs, "foh"), fs)),
    ("held between samples", rms(weighted(acc_samples, fs, "zoh"), fs)),
    ("Wk augmented, ZOH", rms(aug, fs)),
]:
    print(f"{name:22s} {value:.4f} m/s^2 ({value / truth - 1:+.2%})")
