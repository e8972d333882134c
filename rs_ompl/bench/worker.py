"""``python -m rs_ompl.bench.worker SPEC_JSON``: run one benchmark spec, print its record."""

from __future__ import annotations

import json
import math
import os
import sys

from .runs import RunSpec, execute


def _clean(value):
    """JSON without NaN or infinity (they become null)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list):
        return [_clean(v) for v in value]
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    return value


def main() -> None:
    spec = RunSpec(**json.loads(sys.argv[1]))
    print(json.dumps(_clean(execute(spec))), flush=True)
    sys.stderr.flush()
    # ompl 1.7.0's BIT* and ABIT* crash in static destructors at interpreter exit even with
    # the compat shim; the record is out, so leave without running them.
    os._exit(0)


if __name__ == "__main__":
    main()
