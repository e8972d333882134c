"""A binary min-heap on two arrays (keys and values), allocation-free, for the compiled
neighbour queries and roadmap searches: ``keys[:n]``, ``vals[:n]`` hold the heap, the caller
keeps ``n`` and sizes the arrays for every push."""

from __future__ import annotations

from .jitkey import kjit


@kjit
def heap_push(keys, vals, n, key, val):
    """Push ``(key, val)`` onto the heap of size ``n``; the new size."""
    i = n
    while i > 0:
        up = (i - 1) >> 1
        if keys[up] <= key:
            break
        keys[i], vals[i] = keys[up], vals[up]
        i = up
    keys[i], vals[i] = key, val
    return n + 1


@kjit
def heap_pop(keys, vals, n):
    """Remove the least key of the heap of size ``n`` (``n > 0``): ``(key, val, n - 1)``."""
    key, val = keys[0], vals[0]
    n -= 1
    last_key, last_val = keys[n], vals[n]
    i = 0
    while True:
        c = 2 * i + 1
        if c >= n:
            break
        if c + 1 < n and keys[c + 1] < keys[c]:
            c += 1
        if keys[c] >= last_key:
            break
        keys[i], vals[i] = keys[c], vals[c]
        i = c
    if n > 0:
        keys[i], vals[i] = last_key, last_val
    return key, val, n
