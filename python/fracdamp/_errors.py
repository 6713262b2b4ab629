# SPDX-License-Identifier: MIT
"""Exceptions: a failed library call raises one carrying its fd_status.

The message is fd_status_string(status) and, where the library gave one,
the detail of fd_last_error_message() ("fn: argument and rule"). The
detail is per thread in the library; ctypes runs a call on the calling
Python thread, so reading it right after the failed call is safe.
"""
from ._lib import lib

# fd_status values (status.h; they only grow).
FD_OK = 0
FD_ENULL, FD_ENOTFINITE, FD_EDOMAIN, FD_ESIZE, FD_ENOMEM, FD_EBACKEND = 1, 2, 3, 4, 5, 6
FD_ESTATE, FD_EDIVERGED, FD_ECANCELLED, FD_ENOCONVERGE = 7, 8, 9, 10
FD_EFORMAT, FD_EMISMATCH, FD_EUNSTABLE = 11, 12, 13

STATUS_NAMES = {
    FD_OK: "FD_OK", FD_ENULL: "FD_ENULL", FD_ENOTFINITE: "FD_ENOTFINITE",
    FD_EDOMAIN: "FD_EDOMAIN", FD_ESIZE: "FD_ESIZE", FD_ENOMEM: "FD_ENOMEM",
    FD_EBACKEND: "FD_EBACKEND", FD_ESTATE: "FD_ESTATE", FD_EDIVERGED: "FD_EDIVERGED",
    FD_ECANCELLED: "FD_ECANCELLED", FD_ENOCONVERGE: "FD_ENOCONVERGE",
    FD_EFORMAT: "FD_EFORMAT", FD_EMISMATCH: "FD_EMISMATCH", FD_EUNSTABLE: "FD_EUNSTABLE",
}


class FracdampError(Exception):
    """A libfracdamp call failed. .status is the fd_status (an int),
    .status_name its C name, .detail the library's fd_last_error_message()
    ("" when it set none), .function the C function that failed."""

    def __init__(self, status, detail="", function=None, message=None):
        self.status = int(status)
        self.status_name = STATUS_NAMES.get(self.status, f"fd_status {self.status}")
        self.detail = detail
        self.function = function
        text = message if message is not None else status_string(self.status)
        if detail:
            text = f"{text}: {detail}"
        super().__init__(text)


class FracdampValueError(FracdampError, ValueError):
    """An argument the library refused: FD_ENULL, FD_ENOTFINITE, FD_EDOMAIN,
    FD_ESIZE, FD_EBACKEND (and the package's own checks of keyword values)."""


class FracdampMemoryError(FracdampError, MemoryError):
    """FD_ENOMEM: an allocation failed."""


class DivergedError(FracdampError):
    """FD_EDIVERGED: the integration (or a sample of an ensemble) diverged.
    .t is the time reached (sample) or .sample the sample that diverged
    (ensemble); the other is None. The CLI's exit status 3. From moments():
    a variance that is not finite (.t the transient row's time, None when
    stationary); the CLI's exit status 1 there."""

    def __init__(self, status, detail="", function=None, message=None, t=None, sample=None):
        super().__init__(status, detail, function, message)
        self.t = t
        self.sample = sample


_VALUE = {FD_ENULL, FD_ENOTFINITE, FD_EDOMAIN, FD_ESIZE, FD_EBACKEND}


def status_string(status):
    return lib.fd_status_string(int(status)).decode("utf-8", "replace")


def last_error_message():
    """fd_last_error_message() of this thread, as str."""
    return lib.fd_last_error_message().decode("utf-8", "replace")


def error_for(status, function=None, detail=None, **extra):
    """The exception for a failed call's status, with the library's detail
    (by default read now: call right after the failure)."""
    if detail is None:
        detail = last_error_message()
    if status in _VALUE:
        cls = FracdampValueError
    elif status == FD_ENOMEM:
        cls = FracdampMemoryError
    elif status == FD_EDIVERGED:
        return DivergedError(status, detail, function, **extra)
    else:
        cls = FracdampError
    return cls(status, detail, function)


def option_error(command, option, text):
    """A keyword value refused by the package before any library call, worded
    like the CLI's one line ("--t-end: must be >= 0") with the keyword's
    Python name. A FracdampValueError with status FD_EDOMAIN (so also a
    ValueError)."""
    return FracdampValueError(FD_EDOMAIN, "", None,
                              message=f"fracdamp.{command}: {option}: {text}")


def invoke(name, *args):
    """lib.name(*args) -> (status, detail). The detail is "" on success,
    and on failure fd_last_error_message() if this call set it. The message
    is kept like errno (a failure that sets none leaves an older one), so a
    message unchanged by the call counts only if it names the function."""
    before = lib.fd_last_error_message()
    status = getattr(lib, name)(*args)
    if status == FD_OK:
        return status, ""
    after = lib.fd_last_error_message()
    fresh = after != before or after.startswith(name.encode() + b": ")
    return status, after.decode("utf-8", "replace") if fresh else ""


def call(name, *args):
    """lib.name(*args), raising the matching exception unless it is FD_OK."""
    status, detail = invoke(name, *args)
    if status != FD_OK:
        raise error_for(status, name, detail)
