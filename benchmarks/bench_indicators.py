"""Benchmark: every indicator of one signal, and the pyFFTW / numpy FFT time ratio.

Prints, in one process:

* wall time of ``gearvib.signals.indicators`` on a 10 s, 20 kHz signal
  (2·10⁵ samples; goal < 1 s) and on a 10⁶-sample signal, with each FFT
  backend;
* for the FFT sizes the indicators use (whole-record rfft/ifft, a TSA
  revolution, STFT frames of 256, kurtogram bands), the time of pyFFTW
  over the time of numpy (< 1: pyFFTW faster).

Run: ``.venv/bin/python benchmarks/bench_indicators.py`` (seeded, ~1 min).
"""

from __future__ import annotations

import time

import numpy as np

from gearvib.signals import fft_backend, indicators

FS, RPM, TEETH = 20000.0, 500.0, 66


def signal(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    fr = RPM / 60
    x = (1 + 0.1 * np.cos(2 * np.pi * fr * t)) * np.cos(2 * np.pi * TEETH * fr * t)
    x += 0.3 * rng.standard_normal(n)
    hits = rng.choice(n - 200, size=n // 20000, replace=False)
    for i in hits:
        x[i : i + 200] += 5 * np.exp(-np.arange(200) / 20) * np.sin(np.arange(200) * 1.9)
    return x


def best_of(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def fft_ratio(kind: str, shape: tuple[int, ...], repeat: int = 5) -> tuple[float, float]:
    rng = np.random.default_rng(1)
    x = rng.standard_normal(shape)
    if kind == "ifft":
        x = x + 1j * rng.standard_normal(shape)
    out = []
    for name in ("numpy", "pyfftw"):
        fft_backend.set_backend(name)
        f = getattr(fft_backend, kind)
        f(x, axis=-1)  # plan / warm the cache
        out.append(best_of(lambda f=f: f(x, axis=-1), repeat))
    fft_backend.set_backend("auto")
    return out[0], out[1]


def main() -> None:
    print(f"FFT backend in use by default: {fft_backend.backend()}")
    for n, what in ((200_000, "10 s at 20 kHz"), (1_000_000, "10^6 samples (50 s at 20 kHz)")):
        x = signal(n)
        res = {}
        for name in ("numpy", "pyfftw"):
            fft_backend.set_backend(name)
            indicators(x, FS, rotation_frequency=RPM / 60, teeth=TEETH,
                       teeth_mate=59)  # warm-up
            res[name] = best_of(lambda x=x: indicators(x, FS, rotation_frequency=RPM / 60,
                                                       teeth=TEETH, teeth_mate=59))
        fft_backend.set_backend("auto")
        goal = "  (goal < 1 s)" if n == 200_000 else ""
        print(f"all indicators, {what}: numpy {res['numpy']:.3f} s, "
              f"pyfftw {res['pyfftw']:.3f} s, ratio {res['pyfftw'] / res['numpy']:.2f}{goal}")
    print("FFT sizes used by the indicators: time pyfftw / numpy")
    cases = [
        ("rfft", (200_000,)), ("ifft", (200_000,)), ("rfft", (1_000_000,)),
        ("ifft", (1_000_000,)), ("rfft", (2400,)), ("rfft", (781, 256)),
        ("ifft", (256, 390)), ("ifft", (768, 130)),
    ]
    for kind, shape in cases:
        t_np, t_fw = fft_ratio(kind, shape)
        print(f"  {kind:5s} {str(shape):14s} numpy {t_np * 1e3:8.3f} ms  "
              f"pyfftw {t_fw * 1e3:8.3f} ms  ratio {t_fw / t_np:.2f}")


if __name__ == "__main__":
    main()
