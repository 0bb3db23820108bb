# %% [markdown]
# # The paper's interception, from Python
#
# Loads the paper's scenario, tunes FOSMC's gains as `waylay tune` does, runs the three
# headings of the paper (the reference itself, the line of sight and the interception
# heading, theta_TVR) with the tuned gains, and draws Fig. 7's paths and the tracking errors.
# Runs as a script (`python examples/python/paper.py --out runs/python`) or cell by cell in a
# notebook (each `# %%` is a cell).

# %%
import argparse
import os
import pathlib
import sys

import matplotlib

if "ipykernel" not in sys.modules:
    matplotlib.use("Agg")  # headless as a script
import matplotlib.pyplot as plt

import waylay

ROOT = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--out", type=pathlib.Path, default=ROOT / "runs" / "python")
args, _ = parser.parse_known_args()

# What this script writes carries its mark; it replaces only such files, by a temporary name and
# a rename, and never a symlink, a folder or a file of the user's.
MARK = "waylay examples/python/paper.py"
FIGURES = [args.out / "paths.svg", args.out / "errors.svg"]


def refused(path):
    """Why `path` is not this script's to replace, or None."""
    if path.is_symlink() or (path.exists() and not path.is_file()):
        return "not a regular file"
    if path.exists():
        with open(path, "rb") as f:
            if MARK.encode() not in f.read(1 << 16):
                return "not written by this script"
    return None


if args.out.is_symlink():
    sys.exit(f"error: {args.out}: a symlink; --out takes a folder of its own")
args.out.mkdir(parents=True, exist_ok=True)
for path in FIGURES:
    if (why := refused(path)) is not None:
        sys.exit(f"error: {path}: {why}; nothing was replaced (choose another --out)")


def save(fig, path):
    """`fig` as SVG at `path`, marked as this script's, through a temporary name."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    fig.savefig(tmp, format="svg", metadata={"Creator": MARK})
    os.replace(tmp, path)

# Text stays text in the SVG, so that its labels can be read (and tested).
plt.rcParams["svg.fonttype"] = "none"

# %% The paper's scenario and its tune
paper = waylay.load(ROOT / "scenarios" / "paper-circle.toml")
tuned = paper.tune(seed=1)
print(f"tuned {tuned.gains} with best cost {tuned.best_cost:.6f} (the paper's J, eq. 24)")

# %% The three headings with the tuned gains
HEADINGS = {"reference": "theta_TR (the reference)", "line_of_sight": "theta_LOS", "intercept": "theta_TVR (interception)"}
runs = {h: tuned.scenario.with_values({"heading.strategy": h}).simulate() for h in HEADINGS}
for h, run in runs.items():
    s = run.summary
    conv = s["convergence_tracking_s"]
    conv = "never" if conv is None else f"{conv:.3f} s"
    print(f"{h:>14}: ITSE (tracking) {s['itse_tracking']:.4f}, converged {conv}")

# %% Fig. 7: the paths
fig, ax = plt.subplots(figsize=(6, 6))
first = next(iter(runs.values()))
ax.plot(first["x_d"], first["y_d"], "k--", label="target's path (eq. 27)")
for h, run in runs.items():
    ax.plot(run["x"], run["y"], label=HEADINGS[h])
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_aspect("equal")
ax.set_title("The robot's paths with the tuned FOSMC gains")
ax.legend(loc="upper right")
save(fig, FIGURES[0])

# %% The tracking errors
fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
for h, run in runs.items():
    for a, column, label in zip(axes, ["xe_tracking", "ye_tracking", "thetae_tracking"], ["x_e (m)", "y_e (m)", "theta_e (rad)"]):
        a.plot(run["t"], run[column], label=HEADINGS[h])
        a.set_ylabel(label)
axes[-1].set_xlabel("t (s)")
axes[0].set_title("Tracking errors")
axes[0].legend(loc="upper right")
save(fig, FIGURES[1])
print(f"wrote {args.out / 'paths.svg'} and {args.out / 'errors.svg'}")
