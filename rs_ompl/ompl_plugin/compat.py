"""Everything in rs_ompl that needs OMPL imports ``ob``/``og``/``ou`` from here, after the
exit-crash cure (:mod:`rs_ompl.ompl_plugin.exit_cure`, also applied by ``import rs_ompl``)."""

from __future__ import annotations

from .exit_cure import install

install()

from ompl import base as ob  # noqa: E402
from ompl import geometric as og  # noqa: E402
from ompl import util as ou  # noqa: E402

ou.setLogLevel(ou.LOG_WARN)

__all__ = ["ob", "og", "ou"]
