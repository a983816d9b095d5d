# %% [markdown]
# # The paper's static pose chart, from Python
#
# The bucket's centre of gravity and carry angle over the paper's three cycles (hoist 31,
# 28.8 and 26.9 ft; drag 11 to 15 ft by 0.25 ft) on the embedded 1/16-scale reference rig,
# computed by the `dragline` package and drawn with matplotlib. Cells are marked `# %%`, so
# the file opens as a notebook in Jupyter (jupytext) or VS Code; as a script it writes
# `pose-chart.png` (or the path given as its argument).
#
#     pip install . matplotlib        # from the repository
#     python examples/python/pose_chart.py

# %%
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import dragline

FT = 0.3048  # m
hoist = [31 * FT, 28.8 * FT, 26.9 * FT]
drag = [(11 + 0.25 * k) * FT for k in range(17)]

# %% [markdown]
# One call: 51 static equilibria, each certified at rest. Columns in SI units, the same as
# `dragline chart --hoist 31ft,28.8ft,26.9ft --drag 11ft:15ft:0.25ft` writes to chart.csv.

# %%
table = dragline.chart(hoist, drag, as_frame=False)
ok = table["status"] == "converged"
print(f"{int(ok.sum())} of {len(ok)} points converged")

# %%
fig, (pose, carry) = plt.subplots(1, 2, figsize=(11, 4.5))
for h in hoist:
    cycle = ok & np.isclose(table["hoist_m"], h)
    label = f"hoist {h / FT:.1f} ft"
    pose.plot(table["bucket_cg_x_m"][cycle], table["bucket_cg_z_m"][cycle], "o-", label=label)
    carry.plot(table["drag_m"][cycle] / FT, table["carry_angle_deg"][cycle], "o-", label=label)
pose.set(xlabel="bucket CG x (m)", ylabel="bucket CG z (m)", title="Bucket CG, boom plane")
pose.set_aspect("equal", adjustable="datalim")
carry.set(xlabel="drag length (ft)", ylabel="carry angle (deg)", title="Carry angle")
for ax in (pose, carry):
    ax.grid(True, alpha=0.3)
    ax.legend()
fig.tight_layout()

# %%
out = sys.argv[1] if len(sys.argv) > 1 else "pose-chart.png"
fig.savefig(out, dpi=100)
print(f"written {out}")
