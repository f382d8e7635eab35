"""SIGTERM during an import (scenarios._cli.guarded): the interrupt waits until the module is whole.

An interrupt raised inside a module's initialisation leaves it half made (an extension module then fails with
"ImportError: initialization failed", a held import lock can keep the process from ever exiting). The module
below sends the process SIGTERM from inside its own body; the run must end with status 130 all the same, and
the module must be complete (its last line ran).
"""

from __future__ import annotations

import importlib
import os
import signal
import sys
import time

from scenarios._cli import guarded

#: Longest wait for the deferred interrupt (s): far above scenarios._cli.IMPORT_RETRY.
DELIVERED_WITHIN = 5.0

MODULE = """\
import os, signal, time
os.kill(os.getpid(), signal.SIGTERM)
time.sleep(0.2)  # the interrupt is pending while this runs
complete = True
"""


def test_sigterm_inside_an_import_is_delivered_after_it(tmp_path, monkeypatch):
    name = "sigterm_inside_import_probe"
    (tmp_path / f"{name}.py").write_text(MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    reached = []
    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGALRM)

    def run() -> int:
        importlib.import_module(name)
        reached.append("imported")
        time.sleep(DELIVERED_WITHIN)  # the interrupt arrives during this
        reached.append("not interrupted")
        return 0

    try:
        code = guarded("probe", run)
        assert code == 130
        assert reached == ["imported"]
        assert sys.modules[name].complete is True
        assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGALRM)) == before  # restored
        assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)  # no retry left armed
    finally:
        sys.modules.pop(name, None)


def test_sigterm_outside_an_import_interrupts_at_once():
    started = time.monotonic()

    def run() -> int:
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(DELIVERED_WITHIN)
        return 0

    assert guarded("probe", run) == 130
    assert time.monotonic() - started < DELIVERED_WITHIN
