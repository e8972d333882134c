"""numba's cache keys: every module of the math layer with compiled code is hashed into
:data:`rs_ompl.rs.jit.KERNEL_SOURCES` (a module missing from the list would let the cache serve
kernels compiled from an older state of it to the functions that take it in)."""

from __future__ import annotations

import ast
from pathlib import Path

from rs_ompl.rs.jit import KERNEL_FILES

RS = Path(__file__).resolve().parent.parent / "rs_ompl" / "rs"
COMPILERS = {"njit", "kjit", "jit", "vectorize", "guvectorize", "cfunc", "generated_jit"}


def compiles(source: str) -> bool:
    """Whether the module's code names a numba compiler (decorator, call or import)."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Name) and node.id in COMPILERS:
            return True
        if isinstance(node, ast.Attribute) and node.attr in COMPILERS:
            return True
        if isinstance(node, ast.alias) and node.name in COMPILERS:
            return True
    return False


def test_the_detector_sees_compiled_code_and_only_that():
    assert compiles("from numba import njit\n@njit(cache=True)\ndef f():\n    return 1\n")
    assert compiles("import numba\nf = numba.njit(lambda: 1)\n")
    assert not compiles('"""``@njit(cache=True)`` in a docstring"""\nimport math\n')


def test_every_compiled_module_of_the_math_layer_is_in_kernel_sources():
    compiled = {p.name for p in RS.glob("*.py") if compiles(p.read_text())}
    assert {"geometric.py", "weighted.py", "weighted_floors.py"} <= compiled
    missing = sorted(compiled - set(KERNEL_FILES))
    assert not missing, f"compiled modules missing from rs/jit.py KERNEL_FILES: {missing}"


def test_every_listed_file_exists():
    assert all((RS / name).is_file() for name in KERNEL_FILES)
