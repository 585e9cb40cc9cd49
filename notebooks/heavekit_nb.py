"""What the notebooks share: run build/bin/heavekit (the numbers come from it, never
from a second implementation here), read its JSON and CSV, and save figures."""
import json
import os
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BINARY = Path(os.environ.get("HEAVEKIT_BIN", ROOT / "build" / "bin" / "heavekit"))
FIGURES = ROOT / "notebooks" / "figures"
WORK = ROOT / "build" / "notebooks"  # scratch files (time series), never committed
SHARED_DATA = ROOT.parent / "shared" / "data" / "flume-4PPH"
WAVE_BAND_RAD_S = (2 * np.pi * 0.05, 2 * np.pi * 0.2)  # 0.05-0.2 Hz
FAMILIES = ["standard", "lead_lag", "zero_displacement", "pole_zero"]
LABELS = {"standard": "H", "lead_lag": "Hll", "zero_displacement": "Hzd", "pole_zero": "Hpz"}


def run(*args):
    """stdout of `heavekit ARGS`, run from the repository root; raises on a non-zero exit."""
    done = subprocess.run([str(BINARY), *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"heavekit {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done.stdout


def run_json(*args):
    return json.loads(run(*args, "--json"))


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def scratch(name):
    WORK.mkdir(parents=True, exist_ok=True)
    return WORK / name


def save(fig, name):
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURES / f"{name}.png", dpi=100, bbox_inches="tight")


def wrapped_phase_deg(phase_deg, omega=None, anchor_rad_s=0.63):
    """The (continuous, unwrapped) phase shifted by whole turns so that at anchor_rad_s it
    lies in (-360, 0], where the double integrator sits at -180."""
    p = np.asarray(phase_deg, float)
    at = 0 if omega is None else int(np.argmin(np.abs(np.asarray(omega) - anchor_rad_s)))
    return p - 360.0 * np.ceil(p[at] / 360.0)


def shade_wave_band(ax):
    ax.axvspan(*WAVE_BAND_RAD_S, color="0.92", zorder=0, label="wave band 0.05-0.2 Hz")
