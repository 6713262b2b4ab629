# SPDX-License-Identifier: MIT
"""Deterministic freeing of library handles: every handle a call makes is
owned by a Handles context and freed when the `with` block ends, in the
reverse order of creation, whether it ends normally or by an exception.
Nothing is left to the garbage collector."""
import ctypes

from ._errors import error_for, invoke
from ._lib import lib


class Handles:
    def __init__(self):
        self._owned = []  # (free function name, c_void_p), in creation order
        self._keep = []   # ctypes callbacks and buffers the library points to

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        while self._owned:
            free, ptr = self._owned.pop()
            getattr(lib, free)(ctypes.byref(ptr))  # fd_*_free(&h) sets h to NULL
        self._keep.clear()

    def new(self, create, free, *args):
        """Call create(&h, *args); own h (freed by `free`); return it."""
        ptr = ctypes.c_void_p()
        status, detail = invoke(create, ctypes.byref(ptr), *args)
        if status != 0:
            raise error_for(status, create, detail)
        self._owned.append((free, ptr))
        return ptr

    def keep(self, obj):
        """Keep `obj` (a callback, an array) alive while the handles live."""
        self._keep.append(obj)
        return obj
