"""numba's on-disk cache for the compiled planner, keyed by every source file it takes in.

``@njit(cache=True)`` keys a cache entry by the function's own bytecode and file timestamp
(see :mod:`rs_ompl.rs.jit`): compiled code it takes in from other files (the Reeds-Shepp
kernel, the world's separating-axis test, the other files of this package) is not part of the
key, so an edit there would leave a stale planner in the cache. :func:`kjit` compiles like
``njit(cache=True)`` with :data:`COMPILED_SOURCES`, a hash of all those files (this
package's, this one's with its compile options, the world's collision and pre-filter
modules, and the math layer's :data:`rs_ompl.rs.jit.KERNEL_SOURCES`), added to the key: any
edit of one of them recompiles every function of this package.

It replaces numba's ``FunctionCache`` of the dispatcher by a subclass whose ``_index_key``
appends the hash (numba >= 0.60: ``Dispatcher.enable_caching`` installs
``numba.core.caching.FunctionCache``; ``tests/test_compiled.py`` checks the key).
"""

from __future__ import annotations

from pathlib import Path

from numba import njit
from numba.core.caching import FunctionCache

from ..rs.jit import KERNEL_SOURCES, sources_hash

_PACKAGE = Path(__file__).resolve().parents[1]
FILES = ("world/collision.py", "world/prefilter.py", "compiled/connect.py",
         "compiled/curve_check.py", "compiled/footprint.py", "compiled/heap.py",
         "compiled/index.py", "compiled/jitkey.py", "compiled/kernel.py", "compiled/pricing.py",
         "compiled/prm.py", "compiled/prm_search.py", "rs/word_summary.py")
# the math layer's compiled files are hashed by rs.jit already
COMPILED_SOURCES = sources_hash(_PACKAGE / name for name in FILES) ^ KERNEL_SOURCES


class _KeyedCache(FunctionCache):
    """numba's function cache with :data:`COMPILED_SOURCES` in every index key."""

    def _index_key(self, sig, codegen):
        return (*super()._index_key(sig, codegen), COMPILED_SOURCES)


def kjit(fn=None, **options):
    """``numba.njit(cache=True, **options)`` keyed by :data:`COMPILED_SOURCES`."""

    def wrap(f):
        dispatcher = njit(cache=True, **options)(f)
        dispatcher._cache = _KeyedCache(f)
        return dispatcher

    return wrap if fn is None else wrap(fn)
