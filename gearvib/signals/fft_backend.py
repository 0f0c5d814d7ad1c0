"""The one place that chooses the FFT engine: pyFFTW where installed, numpy otherwise.

Both engines give the same numbers (to round-off); only the speed differs.
``benchmarks/bench_indicators.py`` prints the pyFFTW/numpy time ratio for the
sizes the indicators use. Choose the engine with :func:`set_backend` or the
environment variable ``GEARVIB_FFT`` (``auto`` | ``numpy`` | ``pyfftw``);
``auto`` (the default) takes pyFFTW when it imports.

All functions follow :mod:`numpy.fft` conventions (unnormalised forward
transform) and take N-D arrays with ``axis``. References: Cooley & Tukey
(1965), Math. Comput. 19, 297–301, doi:10.1090/S0025-5718-1965-0178586-1;
Frigo & Johnson (2005), Proc. IEEE 93, 216–231, doi:10.1109/JPROC.2004.840301.
"""

from __future__ import annotations

import os

import numpy as np

from gearvib.errors import check_choice

__all__ = ["backend", "fft", "ifft", "irfft", "rfft", "set_backend"]

_BACKENDS = ("auto", "numpy", "pyfftw")
_state: dict[str, object] = {"name": None, "mod": None}


def _load_pyfftw():
    try:
        import pyfftw
        import pyfftw.interfaces.cache
        import pyfftw.interfaces.numpy_fft as fftw_fft
    except ImportError:  # pragma: no cover - pyfftw is a declared dependency
        return None
    pyfftw.interfaces.cache.enable()
    pyfftw.interfaces.cache.set_keepalive_time(30.0)
    pyfftw.config.PLANNER_EFFORT = "FFTW_ESTIMATE"
    pyfftw.config.NUM_THREADS = 1
    return fftw_fft


def set_backend(name: str = "auto") -> str:
    """Select the FFT engine (``auto``, ``numpy`` or ``pyfftw``); return the one in use.

    Parameters
    ----------
    name : {"auto", "numpy", "pyfftw"}
        ``auto`` takes pyFFTW when it imports.

    Returns
    -------
    str
        The engine in use.

    Examples
    --------
    >>> previous = backend()
    >>> set_backend("numpy")
    'numpy'
    >>> set_backend(previous) == previous
    True
    """
    check_choice("fft backend", name, _BACKENDS)
    mod = None
    if name in ("auto", "pyfftw"):
        mod = _load_pyfftw()
        if mod is None and name == "pyfftw":
            from gearvib.errors import ParameterError

            raise ParameterError("fft backend", name, "pyfftw is not installed")
    _state["mod"] = mod if mod is not None else np.fft
    _state["name"] = "pyfftw" if mod is not None else "numpy"
    return str(_state["name"])


def backend() -> str:
    """Name of the engine in use (``numpy`` or ``pyfftw``).

    Returns
    -------
    str
        ``"numpy"`` or ``"pyfftw"``.

    Examples
    --------
    >>> backend() in ("numpy", "pyfftw")
    True
    """
    if _state["name"] is None:
        set_backend(os.environ.get("GEARVIB_FFT", "auto"))
    return str(_state["name"])


def _mod():
    if _state["mod"] is None:
        backend()
    return _state["mod"]


def rfft(x: np.ndarray, n: int | None = None, axis: int = -1) -> np.ndarray:
    """Real-input forward FFT (numpy.fft.rfft conventions).

    Parameters
    ----------
    x : ndarray
        Input [any unit]; N-D.
    n : int, optional
        Transform length [samples].
    axis : int
        Axis transformed (default -1).

    Returns
    -------
    ndarray
        The transform (unnormalised forward, ``1/n`` inverse), in the input's unit.

    References
    ----------
    Frigo & Johnson (2005), doi:10.1109/JPROC.2004.840301.

    Examples
    --------
    >>> import numpy as np
    >>> rfft(np.array([1.0, 0.0, 0.0, 0.0]))
    array([1.+0.j, 1.+0.j, 1.+0.j])
    """
    return _mod().rfft(x, n=n, axis=axis)


def irfft(X: np.ndarray, n: int | None = None, axis: int = -1) -> np.ndarray:
    """Inverse of :func:`rfft` (numpy.fft.irfft conventions).

    Parameters
    ----------
    X : ndarray
        Spectrum [any unit]; N-D.
    n : int, optional
        Transform length [samples].
    axis : int
        Axis transformed (default -1).

    Returns
    -------
    ndarray
        The transform (unnormalised forward, ``1/n`` inverse), in the input's unit.

    References
    ----------
    Frigo & Johnson (2005), doi:10.1109/JPROC.2004.840301.

    Examples
    --------
    >>> import numpy as np
    >>> irfft(np.array([4.0, 0.0, 0.0]), n=4)
    array([1., 1., 1., 1.])
    """
    return _mod().irfft(X, n=n, axis=axis)


def fft(x: np.ndarray, n: int | None = None, axis: int = -1) -> np.ndarray:
    """Complex forward FFT (numpy.fft.fft conventions).

    Parameters
    ----------
    x : ndarray
        Input [any unit]; N-D.
    n : int, optional
        Transform length [samples].
    axis : int
        Axis transformed (default -1).

    Returns
    -------
    ndarray
        The transform (unnormalised forward, ``1/n`` inverse), in the input's unit.

    References
    ----------
    Frigo & Johnson (2005), doi:10.1109/JPROC.2004.840301.

    Examples
    --------
    >>> import numpy as np
    >>> fft(np.ones(4)).real
    array([4., 0., 0., 0.])
    """
    return _mod().fft(x, n=n, axis=axis)


def ifft(X: np.ndarray, n: int | None = None, axis: int = -1) -> np.ndarray:
    """Complex inverse FFT (numpy.fft.ifft conventions, 1/n normalised).

    Parameters
    ----------
    X : ndarray
        Spectrum [any unit]; N-D.
    n : int, optional
        Transform length [samples].
    axis : int
        Axis transformed (default -1).

    Returns
    -------
    ndarray
        The transform (unnormalised forward, ``1/n`` inverse), in the input's unit.

    References
    ----------
    Frigo & Johnson (2005), doi:10.1109/JPROC.2004.840301.

    Examples
    --------
    >>> import numpy as np
    >>> ifft(np.array([4.0, 0.0, 0.0, 0.0])).real
    array([1., 1., 1., 1.])
    """
    return _mod().ifft(X, n=n, axis=axis)
