"""Write the example measurement files of tests/data/ (run: python tools/make_example_data.py).

Three files hold one and the same synthetic accelerometer record, the way
other tools write them, so that `gearvib indicators` / `plot` can be tried on
"your own measurement" and the readers tested against the writers:

* ``measured_pandas.csv``  — ``pandas.DataFrame.to_csv``: columns ``time`` [s], ``accel`` [m/s²]
* ``measured_savemat.mat`` — ``scipy.io.savemat`` (MATLAB v5): ``acc`` [m/s²], ``fs`` [Hz]
* ``measured_v73.mat``     — MATLAB v7.3 layout (HDF5 with a 512-byte MATLAB
  header, column vectors stored 1 x n) written with h5py: ``acc``, ``fs``

The record: 0.6 s at 10 kHz of a 66-tooth gear at 500 rpm (mesh 550 Hz, two
mesh harmonics), one decaying 3 kHz burst per revolution of that shaft (a
cracked tooth), Gaussian noise; seeded, so the files are reproducible.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pandas as pd
from scipy.io import savemat

FS = 10_000.0  # sampling rate [Hz]
DURATION = 0.6  # record length [s]
RPM = 500.0  # shaft speed [rpm]
TEETH = 66
OUT = Path(__file__).resolve().parent.parent / "tests" / "data"


def record(seed: int = 12) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], acceleration [m/s²]) of the example record."""
    t = np.arange(int(round(DURATION * FS))) / FS
    fr = RPM / 60.0
    fm = TEETH * fr
    x = np.cos(2 * np.pi * fm * t) + 0.3 * np.cos(2 * np.pi * 2 * fm * t + 0.4)
    phase = (t * fr) % 1.0 / fr  # time since the cracked tooth last met [s]
    x += 2.0 * np.exp(-phase / 2e-3) * np.sin(2 * np.pi * 3000.0 * phase)
    x += 0.2 * np.random.default_rng(seed).standard_normal(t.size)
    return t, np.round(x, 6)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    t, x = record()
    pd.DataFrame({"time": t, "accel": x}).to_csv(OUT / "measured_pandas.csv", index=False)
    v5 = OUT / "measured_savemat.mat"
    savemat(v5, {"acc": x, "fs": FS})
    with open(v5, "r+b") as fh:  # a fixed descriptive text instead of the creation date
        fh.write(b"MATLAB 5.0 MAT-file, Platform: posix, Created by: scipy.io.savemat "
                 b"(gearvib tools/make_example_data.py)".ljust(116, b" "))
    path = OUT / "measured_v73.mat"
    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in (("acc", x.reshape(1, -1)), ("fs", np.array([[FS]]))):
            ds = f.create_dataset(name, data=value)
            ds.attrs["MATLAB_class"] = np.bytes_("double")
    header = (b"MATLAB 7.3 MAT-file, Platform: GLNXA64, "
              b"Created by: gearvib tools/make_example_data.py")
    with open(path, "r+b") as fh:  # the MATLAB header in the userblock, as MATLAB writes it
        fh.write(header.ljust(116, b" ") + b"\x00" * 8 + b"\x00\x02" + b"IM")


if __name__ == "__main__":
    main()
