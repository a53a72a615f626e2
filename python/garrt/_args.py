"""Checks of the arguments the package passes to the library: a wrong type is a TypeError naming the
argument and the type given, a wrong value a ValueError."""

import errno
import os

import numpy as np


def wrong_type(where, expected, value):
    """The TypeError of an argument of the wrong type: "WHERE: expected EXPECTED, got REPR (TYPE)"."""
    text = repr(value)
    text = text if len(text) <= 60 else text[:57] + "..."
    return TypeError(f"{where}: expected {expected}, got {text} ({type(value).__name__})")


def path(value, where):
    """A file name as bytes for the library: any str (one with bytes that are not UTF-8 too, as
    os.listdir gives them), bytes or os.PathLike; a name with a NUL byte is refused (the library
    would have opened the file named by the part before it)."""
    try:
        name = os.fsencode(value)
    except TypeError:
        raise wrong_type(where, "a file name (str, bytes or os.PathLike)", value) from None
    if b"\0" in name:
        raise ValueError(f"{where}: a file name cannot contain a NUL byte: {value!r}")
    return name


def output_path(value, where):
    """path() of a file to write: an empty name is refused here (it was the library's "garrt::io::AtomicFile:
    empty target path")."""
    name = path(value, where)
    if not name:
        raise ValueError(f"{where}: an empty file name")
    return name


def reading(call, *files):
    """``call()``, which reads ``files`` (the names as given): an OSError of the library (a bare one,
    without errno or filename) for a file that does not exist is a FileNotFoundError, errno ENOENT,
    ``filename`` the first missing name, the library's message as its ``strerror``."""
    try:
        return call()
    except OSError as error:
        for value in files:
            try:
                os.stat(os.fsencode(value))
            except FileNotFoundError:
                raise FileNotFoundError(errno.ENOENT, str(error), os.fspath(value)) from None
            except (OSError, ValueError):
                pass
        raise


def floats(a, where):
    """``a`` as a float array; numpy's errors name the argument (its "could not convert string to
    float" named nothing), and a complex or bool array is a TypeError (a complex one lost its imaginary
    parts silently, a bool one was read as zeros and ones)."""
    if isinstance(a, (str, bytes)):
        raise wrong_type(where, "an array of numbers", a)
    try:
        arr = np.asarray(a)
        if np.iscomplexobj(arr):
            raise wrong_type(where, "an array of real numbers", a)
        if arr.dtype.kind == "b":  # a bool is not a number: np.zeros(6, bool) was read as 0, 0, ...
            raise wrong_type(where, "an array of numbers, not of bools", a)
        return arr.astype(float, copy=False)
    except (TypeError, ValueError, OverflowError) as e:
        if str(e).startswith(where):
            raise
        kind = ValueError if isinstance(e, OverflowError) else type(e)  # [10**400]: a value too large
        raise kind(f"{where}: not an array of numbers: {e}") from None
