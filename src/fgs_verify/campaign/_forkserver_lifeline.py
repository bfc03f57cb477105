"""Imported first by the process pools' fork server: it ends with the process that started
it, and so do the workers it forks (:func:`.lifeline.install_in_forkserver`). Imported
anywhere else (a documentation tool walking the package), it does nothing."""

import sys

from .lifeline import install_in_forkserver


def _in_forkserver() -> bool:
    frame = sys._getframe()
    while frame is not None:
        if (frame.f_code.co_name == "main"
                and frame.f_globals.get("__name__") == "multiprocessing.forkserver"):
            return True
        frame = frame.f_back
    return False


if _in_forkserver():
    install_in_forkserver()
