"""numba's on-disk cache and compiled code taken in from other modules.

``@njit(cache=True)`` keys a function's cache entry by its own bytecode, its own file's
timestamp and the values of its closure variables. Code it calls from other modules (inlined
or linked: :func:`rs_ompl.rs.geometric.solve` inside a sampler, say) is not part of the key, so
after an edit of geometric.py the sampler would keep running the old kernel from the cache.
Functions that take in compiled code from other files are therefore built inside a factory
whose closure holds :data:`KERNEL_SOURCES`, a hash of every file of this package with compiled
code: any edit of one of them gives those functions a new cache key.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

# every module of this package with compiled code (tests/test_jit_sources.py checks it), and
# the ones whose constants it takes in (domain, words, metrics)
KERNEL_FILES = ("angles.py", "domain.py", "symmetry.py", "path.py", "geometric.py", "solver.py",
                "words.py", "weighted.py", "weighted_words.py", "weighted_cusps.py",
                "weighted_floors.py", "word_summary.py", "metrics.py", "table3.py",
                "sampling.py")


def sources_hash(paths) -> int:
    """A 63-bit hash of the contents of ``paths``."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(Path(path).read_bytes())
    return int.from_bytes(digest.digest()[:8], "little") >> 1


KERNEL_SOURCES = sources_hash(Path(__file__).with_name(name) for name in KERNEL_FILES)
