# SPDX-License-Identifier: MIT
"""Ctrl-C during a long library call raises KeyboardInterrupt (issue 26).

Python runs its signal handlers on the main thread only, between two
bytecodes. A SIGINT that arrives while the main thread is inside a C call
therefore waits for the call's end (an ensemble ran on to its last sample),
and one handled inside a ctypes callback is swallowed by ctypes ("Exception
ignored on calling ctypes callback function"), which returned 0 or garbage:
the run ended as FracdampError "a user callback asked to stop".

So a long call runs on a helper thread while the calling thread waits here
in Python, waking every POLL_S seconds (a signal may be delivered to any
thread of the process, and then interrupts no wait of the main one), where
KeyboardInterrupt - or whatever else a signal handler raises - is raised
as usual. The wait then sets `stop`, which every callback of the call
checks (a row or progress callback returns non-zero, a PSD returns NaN),
waits for the call to return - it writes into buffers and handles the
caller owns and frees - and raises the exception instead of the call's
status. A further Ctrl-C during that wait is not lost: the first one is
raised. A call made from another thread (no signal handler runs there)
runs on that thread.

The library's per-thread detail (fd_last_error_message) is read on the
thread that made the call, by invoke()."""
import threading

from ._errors import invoke

POLL_S = 0.05  # how often the waiting thread looks at the signals


class Call:
    """One interruptible library call: `stop` is set once the caller was
    interrupted; the call's callbacks look at it."""

    def __init__(self):
        self.stop = False

    def invoke(self, name, *args):
        """invoke(name, *args) -> (status, detail), interruptible: when the
        wait is interrupted, that exception is raised, whatever the status."""
        if threading.current_thread() is not threading.main_thread():
            return invoke(name, *args)
        outcome, finished = [], [False]
        done = threading.Lock()  # held until the call is over
        done.acquire()

        def work():
            try:
                if not self.stop:  # set before the thread ran: no call
                    outcome.append((invoke(name, *args), None))
            except BaseException as exc:  # e.g. ctypes' ArgumentError: the caller's
                outcome.append((None, exc))
            finally:
                finished[0] = True
                done.release()
        helper = threading.Thread(target=work, name=f"fracdamp: {name}", daemon=True)
        try:
            helper.start()
            while not finished[0]:
                done.acquire(timeout=POLL_S)
        except BaseException as exc:  # KeyboardInterrupt, or a signal handler's own
            self.stop = True
            # A call that began writes into the caller's buffers and handles
            # until it returns: wait, even through another interruption. (A
            # thread not yet running sees `stop` and makes no call.)
            while helper.is_alive() and not finished[0]:
                try:
                    done.acquire(timeout=POLL_S)
                except BaseException:
                    pass
            raise exc
        helper.join()
        result, error = outcome[0]
        if error is not None:
            raise error
        return result
