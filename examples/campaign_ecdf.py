# %% [markdown]
# # A small campaign and the ECDF of its position ISE
#
# Notebook-style (cells marked `# %%`; runs as a plain script too). Needs the `quadctl` Python
# package and matplotlib:
#
#     pip install maturin matplotlib
#     maturin develop --release -m crates/quadctl-py/Cargo.toml
#     python examples/campaign_ecdf.py          # writes campaign_ecdf.png
#
# The campaign: 40 draws of the paper's circle with the mass, the inertia and the first gust
# drawn at random, each flown by both controllers (docs/campaign.md, docs/python.md).

# %%
import pathlib
import tempfile

import matplotlib

matplotlib.use("Agg")  # no display needed; drop this line in a notebook
import matplotlib.pyplot as plt
import numpy as np

import quadctl

CAMPAIGN = """
[campaign]
name = "ecdf-example"
base = "circle"
runs = 40
seed = 2010
controllers = ["mpc-hinf", "backstepping"]

[[vary]]
key = "plant.mass_scale"
dist = "uniform"
low = 0.7
high = 1.3

[[vary]]
key = "plant.inertia_scale"
dist = "uniform"
low = 0.7
high = 1.3

[[vary]]
key = "disturbance[0].value"
dist = "normal"
mean = 1.0
std = 0.3
"""

# %%
with tempfile.TemporaryDirectory() as d:
    path = pathlib.Path(d) / "ecdf-example.toml"
    path.write_text(CAMPAIGN)
    campaign = quadctl.Campaign.load(path)

result = campaign.run(progress=lambda done, total: print(f"\r{done}/{total} runs", end=""))
print()
rows = result.rows

# %%
# Position ISE, ise_x + ise_y + ise_z [m²·s], of the completed runs of each controller.
ise = rows["ise_x"] + rows["ise_y"] + rows["ise_z"]
completed = rows["termination"] == "completed"
fig, ax = plt.subplots(figsize=(6, 4))
for controller in ("mpc-hinf", "backstepping"):
    mine = np.sort(ise[(rows["controller"] == controller) & completed])
    ax.step(mine, np.arange(1, len(mine) + 1) / len(mine), where="post", label=controller)
ax.set_xlabel("position ISE [m²·s]")
ax.set_ylabel("fraction of draws")
ax.set_title(f"{campaign.name}: {campaign.draws} draws")
ax.legend()
fig.tight_layout()
fig.savefig("campaign_ecdf.png", dpi=120)
print("wrote campaign_ecdf.png")

# %%
# The summary is summary.json: completion rates, metric statistics, paired comparisons.
for c in result.summary["bases"][0]["controllers"]:
    print(c["controller"], "completed", c["completion"]["completed"], "of", c["completion"]["runs"])
