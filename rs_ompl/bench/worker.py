"""``python -m rs_ompl.bench.worker SPEC_JSON``: run one benchmark spec, print its record."""

from __future__ import annotations

import json
import os
import sys

from .runs import RunSpec, execute
from .tables import json_safe


def main() -> None:
    spec = RunSpec(**json.loads(sys.argv[1]))
    print(json.dumps(json_safe(execute(spec))), flush=True)
    sys.stderr.flush()
    # ompl 1.7.0's BIT* and ABIT* crash in static destructors at interpreter exit even with
    # the compat shim; the record is out, so leave without running them.
    os._exit(0)


if __name__ == "__main__":
    main()
