"""Atomic file output: write to a temporary file beside the target, then rename.

An interrupted run leaves either the old file or the new one, never a truncated one.
Every file is given the usual mode (``0666`` less the umask), whoever calls.
"""

from __future__ import annotations

import contextlib
import importlib.util
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import xarray as xr


def _read_umask() -> int:
    mask = os.umask(0)  # the only way to read it; done once, at import, before any thread
    os.umask(mask)
    return mask


_UMASK = _read_umask()


@contextlib.contextmanager
def atomic_path(target: str | Path, suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path in ``target``'s directory; on success rename it to ``target``.

    On any exception the temporary file is removed and ``target`` is left untouched.

    Parameters
    ----------
    target : str or Path
        The file to write.
    suffix : str
        Suffix of the temporary file (default ``.tmp``).

    Yields
    ------
    Path
        The temporary file to write.
    """
    target = Path(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=suffix or ".tmp",
                               dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual mode
        os.replace(tmp_path, target)
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def write_bytes(target: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically.

    Parameters
    ----------
    target : str or Path
        The file.
    data : bytes
        Its content.

    Returns
    -------
    Path
        ``target``.
    """
    with atomic_path(target) as tmp:
        tmp.write_bytes(data)
    return Path(target)


def write_text(target: str | Path, text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically.

    Parameters
    ----------
    target : str or Path
        The file.
    text : str
        Its content.

    Returns
    -------
    Path
        ``target``.
    """
    return write_bytes(target, text.encode("utf-8"))


NETCDF_COMPRESSION: dict[str, Any] = {"zlib": True, "complevel": 4, "shuffle": True}
"""Encoding of every variable of a NetCDF file uph writes (NetCDF-4/HDF5, lossless)."""


def netcdf_engine() -> str:
    """The xarray engine :func:`write_netcdf` uses: ``h5netcdf`` (compressed NetCDF-4) when
    it is installed (a dependency of uph), else ``scipy`` (NetCDF-3, uncompressed).

    Returns
    -------
    str
        ``"h5netcdf"`` or ``"scipy"``.
    """
    return "h5netcdf" if importlib.util.find_spec("h5netcdf") is not None else "scipy"


def write_netcdf(ds: xr.Dataset, target: str | Path, compress: bool = True,
                 single_precision: bool = False) -> Path:
    """Write a Dataset as NetCDF atomically, zlib-compressed where the engine allows.

    Parameters
    ----------
    ds : xarray.Dataset
        The run (any Dataset).
    target : str or Path
        File to write; replaced atomically.
    compress : bool
        Compress every variable losslessly (:data:`NETCDF_COMPRESSION`; NetCDF-4 through
        h5netcdf). Lossless: the values read back are the values written.
    single_precision : bool
        Store the float variables as float32 (7 significant digits; about 2.5 times
        smaller once compressed) and only the coordinates as float64. ``uph reproduce``
        writes its runs so; its ``metrics.json`` comes from the float64 runs in memory.

    Returns
    -------
    Path
        ``target``. Read it back with ``xarray.open_dataset(target)`` (any engine that
        reads the format; xarray picks it).
    """
    engine = netcdf_engine()
    encoding: dict[str, dict[str, Any]] = {}
    for name, var in ds.variables.items():
        kind = var.dtype.kind
        enc: dict[str, Any] = {}
        if compress and engine == "h5netcdf" and kind in "fiub":
            enc.update(NETCDF_COMPRESSION)
            if var.ndim and all(n > 0 for n in var.shape):
                # one chunk per variable: HDF5's automatic chunks are small, and zlib
                # compresses a whole run's column ~6 % better than its pieces
                enc["chunksizes"] = tuple(var.shape)
        if single_precision and kind == "f" and name in ds.data_vars:
            enc["dtype"] = "float32"  # coordinates (time) stay float64
        if enc:
            encoding[str(name)] = enc
    with atomic_path(target, suffix=".nc") as tmp:
        ds.to_netcdf(tmp, engine=engine, encoding=encoding)  # type: ignore[call-overload]
    return Path(target)
