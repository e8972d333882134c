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


# The searches whose helpers must stay plain ``@njit``: numba's ``inline="always"`` made each
# one function too large to compile on a first run (``weighted_solve`` 486 s of CPU against
# 95 s plain; ``warm_up()`` 1603 s against 147 s; docs/reports/2026-12-17-weighted-steering.md
# and 2026-12-17-cold-start.md).
PLAIN_NJIT = ("geometric.py", "table3.py", "weighted.py", "weighted_words.py",
              "weighted_floors.py", "weighted_cusps.py")


def inlined(source: str) -> list[str]:
    """The functions of a module compiled with numba's ``inline="always"``."""
    names = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef):
            for deco in node.decorator_list:
                if isinstance(deco, ast.Call) and any(
                        k.arg == "inline" and isinstance(k.value, ast.Constant)
                        and k.value.value == "always" for k in deco.keywords):
                    names.append(node.name)
    return names


def test_the_inlining_detector_sees_it():
    assert inlined('@njit(cache=True, inline="always")\ndef f():\n    return 1\n') == ["f"]
    assert inlined("@njit(cache=True)\ndef f():\n    return 1\n") == []


def test_the_searches_helpers_are_not_inlined_by_numba():
    found = {name: inlined((RS / name).read_text()) for name in PLAIN_NJIT}
    assert not any(found.values()), f"inline='always' in the searches: {found}"
