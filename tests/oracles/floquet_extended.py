"""The Floquet integral of a discretely supported rail, summed in extended precision.

An oracle for `DiscreteTrack`'s closed form of the integral (src/track/discrete.rs): the
trapezoid rule on the lattice sums exactly as the crate writes them, but in numpy's long double
(x86: 64-bit mantissa, three more decimal digits than f64), so that its rounding error at low
frequency, where the free rail's huge receptance cancels the integral to a few parts in 10^5, is
below the closed form's. The inputs (the free rail's waves, the support stiffness) are the
crate's, printed by an ignored test; only the sum is redone.

    cargo test --release --lib oracle_cases -- --ignored --nocapture | grep CASE > cases.txt
    python3 tests/oracles/floquet_extended.py cases.txt     # needs numpy

prints, per case, the extended sum's own convergence (change between 2^19 and 2^20 points) and
the relative errors of the crate's closed form and of its double-precision trapezoid.
"""
import sys

import numpy as np

L = np.longdouble
I = np.clongdouble(1j)


def cplx(re, im):
    return np.clongdouble(0) + L(re) + I * L(im)


def case(line):
    f = line.split()
    beam, freq, u, d = f[1], f[2], L(f[3]), L(f[4])
    v = [cplx(f[5 + 2 * n], f[6 + 2 * n]) for n in range(7)]
    a, k, ks = v[0:2], v[2:4], v[4]
    closed, trapezoid = complex(v[5]), complex(v[6])
    e = [np.exp(-I * kj * d) for kj in k]
    far = [np.exp(-I * kj * (d - u)) for kj in k]
    near = [np.exp(-I * kj * u) for kj in k]
    zero_far = e

    def integrand(theta):
        z = np.exp(I * theta)
        zc = np.conj(z)
        gf = gr = g0 = 0
        for j in range(2):
            dp = 1 - z * e[j]
            dm = 1 - zc * e[j]
            gf = gf + a[j] * (z * far[j] / dp + near[j] / dm)
            g0 = g0 + a[j] * (z * zero_far[j] / dp + 1 / dm)
            gr = gr + a[j] * (zc * far[j] / dm + near[j] / dp)
        return ks * gf * gr / (1 + ks * g0)

    direct = a[0] + a[1]
    estimates = []
    for n in [1 << 19, 1 << 20]:
        theta = 2 * L(np.pi) * np.arange(n, dtype=L) / n
        total = np.clongdouble(0)
        for b in range(0, n, 1 << 16):
            total += np.sum(integrand(theta[b:b + (1 << 16)]))
        estimates.append(direct - total / n)
    ref = complex(estimates[-1])
    converged = abs(complex(estimates[1] - estimates[0])) / abs(ref)
    print(f"{beam:15} {freq:>7} Hz  u = {float(u):.2f} m  extended sum converged to {converged:.1e}"
          f"  closed form {abs(closed - ref) / abs(ref):.1e}  trapezoid {abs(trapezoid - ref) / abs(ref):.1e}")


if __name__ == "__main__":
    for line in open(sys.argv[1]):
        if line.startswith("CASE"):
            case(line)
            sys.stdout.flush()
