"""``python -m rs_ompl.bench.worker SPEC_JSON``: run one benchmark spec, print its record."""

from __future__ import annotations

import json
import sys

from .runs import RunSpec, execute
from .tables import json_safe


def main() -> None:
    spec = RunSpec(**json.loads(sys.argv[1]))
    print(json.dumps(json_safe(execute(spec))), flush=True)


if __name__ == "__main__":
    main()
