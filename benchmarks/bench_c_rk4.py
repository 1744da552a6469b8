"""The compiled Bouc-Wen unit against a naive compiled C RK4 of the same model (not a test).

A plain C program (written out and built with the machine's C compiler, ``cc -O3 -march=native``,
the exponent n = 2 written as ``z * fabs(z)``, no ``pow()``: what a careful engineer writes) integrates the
220 kg x unit with one MR damper (the calibrated Spencer set at the study's 1.08 V, on-off skyhook)
by classical RK4 on every state, the hysteretic variable z included, with the base motion
interpolated linearly and the law held over each step: what one would write by hand. Its step is
halved from one sample until the run stays finite and its weighted RMS acceleration is within
1 % of a run at half that step (the coarsest stable step). The script prints both CPU times (the C
program's own integration loop; ours a whole ``simulate`` call), the ratio, and the two a_w; then
the CPU time per design of a batch of `--designs` such designs (``simulate_batch``, the design's
stiffness varied by +-10 %, all threads' CPU time over the designs) against the same C run.

    python benchmarks/bench_c_rk4.py [--duration 20] [--start 10] [--designs 64]

Targets: a single run at most 1.0 x the C run's CPU time, a design in a batch at most 1.2 x.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

C_SOURCE = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* p: c0a c0b c1a c1b k0 k1 x0 alpha_a alpha_b gamma beta A n ; q: m K command */
static double P[13], M, K, CMD;

static void rhs(double x, double v, double y, double z, double ub, double vb, double I,
                double *dx, double *dv, double *dy, double *dz) {
    double alpha = P[7] + P[8] * I, c0 = P[0] + P[1] * I, c1 = P[2] + P[3] * I;
    double r = x - ub, rd = v - vb;
    double ydot = (alpha * z + c0 * rd + P[4] * (r - y)) / (c0 + c1);
    double w = rd - ydot, az = fabs(z);
    /* n = 2 (the set's exponent, checked by the script): |z|^(n-1) = |z|, |z|^n = z z. */
    double zdot = -P[9] * fabs(w) * z * az - P[10] * w * z * z + P[11] * w;
    double f = c1 * ydot + P[5] * (r - P[6]);
    *dx = v; *dv = -(f + K * r) / M; *dy = ydot; *dz = zdot;
}

int main(int argc, char **argv) {
    FILE *in = fopen(argv[1], "rb");
    int n, sub; double fs;
    if (fread(&n, sizeof n, 1, in) != 1 || fread(&fs, sizeof fs, 1, in) != 1) return 2;
    if (fread(P, sizeof(double), 13, in) != 13 || fread(&M, sizeof M, 1, in) != 1) return 2;
    if (fread(&K, sizeof K, 1, in) != 1 || fread(&CMD, sizeof CMD, 1, in) != 1) return 2;
    double *u = malloc(n * sizeof(double)), *ud = malloc(n * sizeof(double)), *acc = malloc(n * sizeof(double));
    if (fread(u, sizeof(double), n, in) != (size_t)n || fread(ud, sizeof(double), n, in) != (size_t)n) return 2;
    fclose(in);
    sub = atoi(argv[3]);
    double h = 1.0 / (fs * sub);
    double r_eq = P[5] * P[6] / (K + P[5]);
    double x = u[0] + r_eq, v = ud[0], y = r_eq, z = 0.0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
    for (int k = 0; k < n; k++) {
        acc[k] = 0.0;
        if (k == n - 1) break;
        double v_start = v;
        for (int j = 0; j < sub; j++) {
            double a0 = (double)j / sub, a1 = (double)(j + 1) / sub, am = 0.5 * (a0 + a1);
            double ub0 = u[k] + a0 * (u[k + 1] - u[k]), vb0 = ud[k] + a0 * (ud[k + 1] - ud[k]);
            double ubm = u[k] + am * (u[k + 1] - u[k]), vbm = ud[k] + am * (ud[k + 1] - ud[k]);
            double ub1 = u[k] + a1 * (u[k + 1] - u[k]), vb1 = ud[k] + a1 * (ud[k + 1] - ud[k]);
            double I = (v * (v - vb0) > 0.0) ? CMD : 0.0;
            double k1[4], k2[4], k3[4], k4[4];
            rhs(x, v, y, z, ub0, vb0, I, &k1[0], &k1[1], &k1[2], &k1[3]);
            rhs(x + 0.5 * h * k1[0], v + 0.5 * h * k1[1], y + 0.5 * h * k1[2], z + 0.5 * h * k1[3], ubm, vbm, I,
                &k2[0], &k2[1], &k2[2], &k2[3]);
            rhs(x + 0.5 * h * k2[0], v + 0.5 * h * k2[1], y + 0.5 * h * k2[2], z + 0.5 * h * k2[3], ubm, vbm, I,
                &k3[0], &k3[1], &k3[2], &k3[3]);
            rhs(x + h * k3[0], v + h * k3[1], y + h * k3[2], z + h * k3[3], ub1, vb1, I,
                &k4[0], &k4[1], &k4[2], &k4[3]);
            x += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
            v += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
            y += h / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
            z += h / 6.0 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
        }
        acc[k] = (v - v_start) * fs;  /* mean acceleration over the sample interval */
        if (!isfinite(x) || fabs(x - u[k + 1]) > 10.0) { n = -1; break; }
    }
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
    double cpu = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    FILE *out = fopen(argv[2], "wb");
    fwrite(&n, sizeof n, 1, out);
    fwrite(&cpu, sizeof cpu, 1, out);
    if (n > 0) fwrite(acc, sizeof(double), n, out);
    fclose(out);
    return 0;
}
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--start", type=float, default=10.0)
    parser.add_argument("--designs", type=int, default=64, help="designs of the batch (default 64)")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(os.path.dirname(__file__), "..", ".numba_cache"))
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        raise SystemExit("no C compiler (cc or gcc) on this machine; install one to run this benchmark")

    import numpy as np

    from platform_suspension import simulate
    from platform_suspension.simulation import simulate_batch
    from platform_suspension.iso2631 import weighted_rms
    from platform_suspension.models import MRBoucWen
    from platform_suspension.study import default_record

    design = MRBoucWen(3005.4, 1.08)
    mass = 220.0
    base = default_record().axis("x").window(args.start, args.duration)
    p = design.damper_parameters()
    keys = ("c0a", "c0b", "c1a", "c1b", "k0", "k1", "x0", "alpha_a", "alpha_b", "gamma", "beta", "A", "n")
    if p["n"] != 2.0:
        raise SystemExit(f"the C program writes the Bouc-Wen exponent as n = 2; the set has n = {p['n']:g}")

    simulate(design, mass, base)  # compile or load the kernel
    best = min(_cpu(lambda: simulate(design, mass, base)) for _ in range(10))
    ours = simulate(design, mass, base).metrics().weighted_rms_acceleration
    designs = {"k": design.k * np.linspace(0.9, 1.1, args.designs), "command": np.full(args.designs, design.command)}
    simulate_batch(design, designs, mass, base)  # compile or load the kernel
    per_design = min(_cpu(lambda: simulate_batch(design, designs, mass, base)) for _ in range(3)) / args.designs

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "unit.c").write_text(C_SOURCE)
        subprocess.run([compiler, "-O3", "-march=native", "-o", str(tmp / "unit"), str(tmp / "unit.c"), "-lm"], check=True)
        data = tmp / "in.bin"
        with open(data, "wb") as fh:
            np.array([base.n_samples], dtype=np.int32).tofile(fh)
            np.array([base.fs], dtype=np.float64).tofile(fh)
            np.array([p[k] for k in keys] + [mass, design.total_stiffness, design.command], dtype=np.float64).tofile(fh)
            np.asarray(base.displacement, dtype=np.float64).tofile(fh)
            np.asarray(base.velocity, dtype=np.float64).tofile(fh)

        def run_c(substeps):
            """(a_w or None if it diverged, CPU time of the integration loop [s])."""
            out = tmp / "out.bin"
            subprocess.run([str(tmp / "unit"), str(data), str(out), str(substeps)], check=True)
            raw = np.fromfile(out, dtype=np.int32, count=1)
            cpu = float(np.fromfile(out, dtype=np.float64, count=1, offset=4)[0])
            if raw[0] <= 0:
                return None, cpu
            acc = np.fromfile(out, dtype=np.float64, offset=12)
            return float(weighted_rms(acc, base.fs, "Wd")), cpu

        substeps = 1
        previous = None
        while substeps <= 1 << 14:
            a_w, _ = run_c(substeps)
            finer, _ = run_c(2 * substeps)
            if a_w is not None and finer is not None and abs(a_w / finer - 1) < 0.01:
                previous = a_w
                break
            substeps *= 2
        if previous is None:
            raise SystemExit("the C RK4 did not settle below 2^14 sub-steps per sample")
        c_time = min(run_c(substeps)[1] for _ in range(5))

    print(f"Bouc-Wen unit, {args.duration:g} s at {base.fs:g} samples/s from {args.start:g} s")
    print(f"  element scheme (simulate, the unit as a platform): {1e3 * best:.2f} ms CPU, a_w {ours:.4f} m/s^2")
    print(f"  naive C RK4: {substeps} sub-steps per sample (coarsest stable within 1 %), {1e3 * c_time:.2f} ms CPU "
          f"of its integration loop, a_w {previous:.4f} m/s^2")
    print(f"  ratio scheme / C: {best / c_time:.2f} (target <= 1.0)")
    print(f"  batch of {args.designs} (simulate_batch): {1e3 * per_design:.2f} ms CPU per design, "
          f"ratio batch design / C: {per_design / c_time:.2f} (target <= 1.2)")


def _cpu(fn) -> float:
    t = time.process_time()
    fn()
    return time.process_time() - t


if __name__ == "__main__":
    main()
