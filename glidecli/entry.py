"""The console script's entry point.

It installs the signal handlers before anything heavy is imported: a Ctrl-C or SIGTERM while
click, yaml and the rest load ends the process at once with one line and the usual status
(130, 143), not a traceback.  Once :func:`glidecli.cli.main` runs, it installs its own
handlers, which clean up temporary files before exiting.
"""
import os
import signal
import sys


def _early_exit(signum, frame):
    status = 130 if signum == signal.SIGINT else 128 + signum
    os.write(2, b"glidecli: interrupted\n")
    os._exit(status)


def main():
    signal.signal(signal.SIGINT, _early_exit)
    signal.signal(signal.SIGTERM, _early_exit)
    from .cli import main as cli_main

    cli_main(sys.argv[1:])


if __name__ == "__main__":
    main()
