"""The console script's entry point.

It installs the signal handlers before anything heavy is imported: a Ctrl-C, SIGTERM or SIGHUP
while click, yaml and the rest load ends the process at once with one line and the usual
status (130, 143, 129), not a traceback.  What remains is Python's own start-up (the
interpreter, ``site``, the console script's two imports: some 20-50 ms), before any line of
glidecli runs: a Ctrl-C there is Python's KeyboardInterrupt, its traceback and status 130
(or 1 from within ``site``).  Once :func:`glidecli.cli.main` runs, it installs its own
handlers, which clean up temporary files before exiting.

A standard descriptor that the shell closed (``glidecli list >&-``) is opened on /dev/null
first (:func:`reopen_closed_streams`): the command runs as it would with its output thrown
away, instead of failing on a ``sys.stdout`` that Python left as None.
"""
import os
import signal
import sys


def _early_exit(signum, frame):
    status = 130 if signum == signal.SIGINT else 128 + signum
    os.write(2, b"glidecli: interrupted\n")
    os._exit(status)


def reopen_closed_streams():
    """Open each of descriptors 0, 1, 2 that is closed on /dev/null, and give Python a
    ``sys.stdin``/``stdout``/``stderr`` where it left None for a closed one."""
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        try:
            os.fstat(fd)
        except OSError:
            try:
                null = os.open(os.devnull, os.O_RDONLY if fd == 0 else os.O_WRONLY)
            except OSError:
                continue
            if null != fd:
                os.dup2(null, fd)
                os.close(null)
        if getattr(sys, name, None) is None:
            stream = open(fd, "r" if fd == 0 else "w", buffering=1 if fd == 2 else -1,
                          closefd=False, errors="backslashreplace" if fd == 2 else None)
            setattr(sys, name, stream)


def _early_handlers():
    for name in ("SIGHUP", "SIGINT", "SIGTERM"):     # SIGTERM last: caught means all are
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), _early_exit)


def main():
    _early_handlers()
    reopen_closed_streams()
    from .cli import main as cli_main

    cli_main(sys.argv[1:])


if __name__ == "__main__":
    main()
