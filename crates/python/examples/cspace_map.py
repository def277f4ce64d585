"""The seed scene's C-space as a NumPy array, drawn with matplotlib, with a planned path (as
`cspace plan` plans it) and a million random configurations checked in one call.

    python crates/python/examples/cspace_map.py [OUT.png]

Writes OUT.png (default cspace-map.png). Runs headless with MPLBACKEND=Agg.
"""

import sys

import matplotlib.pyplot as plt
import numpy as np

import cspace

out = sys.argv[1] if len(sys.argv) > 1 else "cspace-map.png"

scene = cspace.Scene.seed()  # or cspace.Scene.load("scenes/seed.toml")
grid = scene.cspace_map(resolution=512)  # uint8 (512, 512): 255 free, 0 collision; row = θ1

# A million configurations in one parallel call (the GIL is released while it runs).
chk = scene.checker("exact")
Q = scene.sample(1_000_000, seed=1)
free = ~chk.collides_many(Q)
print(f"{scene.name}: {free.mean():.1%} of random configurations are free; "
      f"the map says {np.mean(grid == 255):.1%}")

plan = scene.plan(samples=1000, seed=1)  # as `cspace plan --samples 1000 --seed 1`
print(f"{plan.planner} path: {len(plan)} waypoints, length {plan.length:.3f} rad, "
      f"{plan.stats['collision_checks']} collision checks")

fig, ax = plt.subplots(figsize=(6, 6))
# Rows are θ1 and columns θ2: put θ1 on the x axis as the study does. Each cell is centred on
# its sample angle (map_extent is half a cell wider than the samples; limited joints span
# their limits); vmin/vmax keep a fully free map white.
ax.imshow(grid.T, origin="lower", extent=scene.map_extent(512), cmap="gray", vmin=0, vmax=255)
# Waypoints are joined the short way round: split_path cuts the line at the 0/2π seam, as the
# CLI's figures do.
for piece in scene.split_path(plan.configs):
    ax.plot(piece[:, 0], piece[:, 1], ".-", color="tab:blue", lw=2)
ax.plot(*scene.start, "o", color="tab:green", label="start")
ax.plot(*scene.goal, "*", color="tab:red", markersize=12, label="goal")
ax.set_xlabel("θ1 (rad)")
ax.set_ylabel("θ2 (rad)")
ax.set_title(f"C-space of `{scene.name}` (white: free)")
ax.legend(loc="upper right")
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
