"""``python -m rs_ompl.bench.worker SPEC_JSON``: run one benchmark spec, print its record."""

from __future__ import annotations

import json
import sys

from ..jsonsafe import dumps
from .runs import RunSpec, execute


def main() -> None:
    spec = RunSpec(**json.loads(sys.argv[1]))
    print(dumps(execute(spec)), flush=True)


if __name__ == "__main__":
    main()
