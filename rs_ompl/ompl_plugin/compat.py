"""The one place that imports OMPL: pins the exit-crash cure before any ompl submodule loads.

ompl 1.7.0's ``ompl/__init__.py`` loads ``site-packages/libompl.so`` globally through
``dll_loader`` while its extension modules link the bundled ``ompl.libs/libompl-*.so``; two
copies of libompl then run their static destructors at interpreter exit (SIGSEGV or
``free(): invalid pointer``). Replacing ``dll_loader`` with a no-op before the first submodule
import removes the crash; the extension modules find their bundled copy by themselves.
Everything in rs_ompl that needs OMPL imports ``ob``/``og``/``ou`` from here.
"""

from __future__ import annotations

import sys
import warnings

import ompl

if "ompl.base" in sys.modules and not getattr(ompl, "_rs_ompl_shim", False):
    warnings.warn(
        "ompl.base was imported before rs_ompl: the exit-crash cure comes too late and the "
        "interpreter may crash at exit; import rs_ompl first",
        RuntimeWarning,
        stacklevel=2,
    )


def _no_dll_loader(*_args, **_kwargs) -> None:
    return None


ompl.dll_loader = _no_dll_loader
ompl._rs_ompl_shim = True

from ompl import base as ob  # noqa: E402
from ompl import geometric as og  # noqa: E402
from ompl import util as ou  # noqa: E402

ou.setLogLevel(ou.LOG_WARN)

__all__ = ["ob", "og", "ou"]
