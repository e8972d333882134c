"""The one place that pins ompl 1.7.0's exit-crash cure; imports no ompl submodule.

ompl 1.7.0's ``ompl/util/__init__.py`` calls ``ompl.dll_loader``, which loads
``site-packages/libompl.so`` globally, while the extension modules link the bundled
``ompl.libs/libompl-*.so``; two copies of libompl then run their static destructors at
interpreter exit (SIGSEGV or ``free(): invalid pointer``). Replacing ``dll_loader`` on the
top-level ``ompl`` package with a no-op before ``ompl.util`` is first imported removes the
crash; the extension modules find their bundled copy by themselves. The top-level package
only defines functions (importing it costs ~0.1 ms and loads no library), so ``import rs_ompl``
applies the cure eagerly, and any later ``from ompl import base`` is safe.
"""

from __future__ import annotations

import sys
import warnings

LATE = ("ompl.base was imported before rs_ompl: the exit-crash cure of ompl 1.7.0 comes too "
        "late and the interpreter may crash at exit; import rs_ompl first")


def _no_dll_loader(*_args, **_kwargs) -> None:
    return None


def install() -> bool:
    """Pin the no-op ``dll_loader`` on ``ompl``; warn and return False when ``ompl.util`` was
    imported before (then libompl is loaded twice already). Idempotent."""
    try:
        import ompl
    except ImportError:  # the math layer works without ompl; the adapter will say so
        return False
    if getattr(ompl, "_rs_ompl_shim", False):
        return True
    in_time = "ompl.util" not in sys.modules
    if not in_time:
        warnings.warn(LATE, RuntimeWarning, stacklevel=3)
    ompl.dll_loader = _no_dll_loader
    ompl._rs_ompl_shim = True
    return in_time
