#!/usr/bin/env python3
"""stickslip from Python, notebook style: the paper's Table 1, its Fig. 5
(the relative angular velocity of the bit, five friction cases) and a
stability map (mu_S x rpm, the severity index with the stick-slip region),
each cell by cell the CLI's numbers. Run as a script:

    python3 python/examples/quickstart.py [OUTPUT_FOLDER]

It prints Table 1 and, when matplotlib is installed, writes fig5.png and
stability-map.png to OUTPUT_FOLDER (default: the current folder); without
matplotlib it says so and draws nothing. Each block below is a notebook cell.
"""
import os
import sys
import time

import numpy as np

import stickslip

out = sys.argv[1] if len(sys.argv) > 1 else "."

# %% The paper's case (Sect. 3.1) and its equivalent parameters (Eqs. 1-7, 15-16)
cfg = stickslip.Config.default()
p = cfg.params()
print("J = %.5g kg m^2, K_D = %.5g N m/rad, omega_n = %.4g rad/s, xi = %g, phi = %.5g rad/s"
      % (p["inertia_kg_m2"], p["stiffness_Nm_per_rad"], p["natural_frequency_rad_s"], p["damping_ratio"],
         p["table_speed_rad_s"]))

# %% Table 1: slip, stick and period per friction case, beside the published values
# (Tang et al. 2015, Table 1: mu_S = 0.85, 0.80, 0.75 stick and slip; 0.70 and 0.65 slide)
published = {0.85: (2.69, 1.82, 4.51), 0.80: (2.81, 1.51, 4.32), 0.75: (3.04, 1.1, 4.14)}
print("\nTable 1     stick-slip  slip [s]  stick [s]  period [s]   published (slip, stick, period)")
for row in stickslip.cycle(cfg):
    mu = row["mu_s"]
    times = [row[k] for k in ("slip_time_s", "stick_time_s", "period_s")]
    text = "  ".join("%8.3f" % t if t is not None else "%8s" % "-" for t in times)
    paper = published.get(round(mu, 2))
    print("mu_S = %.2f  %-10s  %s   %s" % (mu, "yes" if row["stick_slip"] else "no", text,
                                          "%.2f, %.2f, %.2f" % paper if paper else "-"))

crit = stickslip.critical(cfg)
print("\ncritical mu_S - mu_K = %.7g (Sect. 4; smoothed-friction tools find 0.2384)" % crit["delta_mu"])

# %% Fig. 5: the relative angular velocity, 20 s from the breakaway, every case
histories = [stickslip.simulate(cfg, duration=20, dt=1e-3, case=i) for i in range(len(cfg["friction.mu_s"]))]

# %% A stability map: 400 x 300 exact limit cycles, the GIL released (threads would split it)
t0 = time.perf_counter()
m = stickslip.map(cfg, x=("friction.mu_s", 0.5, 1, 400), y=("drive.rpm", 20, 200, 300))
print("map: %d x %d cells in %.3f s, %d with stick-slip" % (len(m["x"]), len(m["y"]), time.perf_counter() - t0,
                                                         int(np.nansum(m["stick_slip"]))))

# %% The pictures (matplotlib, if installed)
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figures drawn (Debian: apt-get install python3-matplotlib)")
    sys.exit(0)

colours = ["tab:blue", "tab:brown", "tab:green", "black", "tab:red"]
fig, ax = plt.subplots(figsize=(8, 4.5))
for i, (h, mu) in enumerate(zip(histories, cfg["friction.mu_s"])):
    ax.plot(h["t_s"], h["omega_rel_rad_s"], color=colours[i % len(colours)], lw=1, label="mu_S = %.2f" % mu)
ax.set_xlabel("t [s]")
ax.set_ylabel("relative angular velocity [rad/s]")
ax.set_title("Fig. 5: relative angular velocity of the bit (mu_K = %.2f)" % cfg["friction.mu_k"])
ax.legend(loc="upper right", fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "fig5.png"), dpi=120)

fig, ax = plt.subplots(figsize=(7, 5))
extent = [m["x"][0], m["x"][-1], m["y"][0], m["y"][-1]]
im = ax.imshow(m["ssi"], origin="lower", aspect="auto", extent=extent, cmap="viridis")
ax.contour(m["x"], m["y"], m["stick_slip"], levels=[0.5], colors="black", linewidths=1)
fig.colorbar(im, ax=ax, label="stick-slip severity index")
ax.set_xlabel("static friction coefficient mu_S")
ax.set_ylabel("table speed [rpm]")
ax.set_title("stability map (black: the stick-slip boundary)")
fig.tight_layout()
fig.savefig(os.path.join(out, "stability-map.png"), dpi=120)
print("wrote %s and %s" % (os.path.join(out, "fig5.png"), os.path.join(out, "stability-map.png")))
