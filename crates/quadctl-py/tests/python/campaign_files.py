"""Small campaign files for the tests: short runs, a few draws."""

SMALL = """
[campaign]
name = "small"
base = "circle"
runs = {runs}
seed = 7
controllers = ["mpc-hinf", "backstepping"]
set = {{ "duration_s" = {duration} }}

[[vary]]
key = "plant.mass_scale"
dist = "uniform"
low = 0.7
high = 1.3

[[vary]]
key = "disturbance[0].value"
dist = "normal"
mean = 1.0
std = 0.3
"""


def small(tmp_path, runs=6, duration=1.0, name="small.toml"):
    path = tmp_path / name
    path.write_text(SMALL.format(runs=runs, duration=duration))
    return path
