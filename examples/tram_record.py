"""Write a realistic floor-vibration record of a tram as a user's instrument would: a text file.

500 samples/s, 300 s, three columns ``x y z`` separated by spaces, m/s^2, no header and no time
column; gravity (9.81 m/s^2) and a sensor offset in z, offsets and a slow drift in x and y, a
running stretch with a 2.4 Hz bogie line over broadband ride vibration, and a stop (the
tram at a platform, 60-95 s) where only low-level noise remains. Deterministic (seed 2631).

Run: ``.venv/bin/python examples/tram_record.py tram.txt [SEED]``, then
``platform-suspension evaluate tram.txt --columns x,y,z --fs 500 --out tram_evaluation``.
"""

import sys

import numpy as np
from scipy.signal import butter, sosfiltfilt

FS = 500.0
DURATION_S = 300.0


def tram_record(seed: int = 2631) -> np.ndarray:
    """The (n, 3) accelerations [m/s^2] in x, y, z."""
    rng = np.random.default_rng(seed)
    n = int(DURATION_S * FS)
    t = np.arange(n) / FS
    envelope = np.where((t >= 60.0) & (t < 95.0), 0.03, 1.0)
    band = butter(4, [0.8, 40.0], btype="bandpass", fs=FS, output="sos")
    columns = []
    for axis, (offset, drift, line, level) in enumerate(((0.21, 0.001, 0.30, 0.35), (-0.12, -0.0008, 0.22, 0.30),
                                                         (9.81 + 0.05, 0.0, 0.12, 0.45))):
        broadband = sosfiltfilt(band, rng.standard_normal(n))
        broadband *= level / broadband.std()
        bogie = line * np.sin(2 * np.pi * 2.4 * t + rng.uniform(0, 2 * np.pi))
        columns.append(offset + drift * t + envelope * (broadband + bogie))
    return np.column_stack(columns)


if __name__ == "__main__":
    path = sys.argv[1] if len(sys.argv) > 1 else "tram.txt"
    seed = int(sys.argv[2]) if len(sys.argv) > 2 else 2631
    np.savetxt(path, tram_record(seed), fmt="%.6f", delimiter=" ")
    print(path)
