#!/usr/bin/env bash
# The realism ladder (docs/realism.md): build (Release), fly every rung of
# scenarios/realism-ladder/rungs.toml with every controller, write out/realism-ladder/ladder.md.
# Extra arguments go to tools/realism/ladder.py (e.g. --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target quadsmc_cli
exec /usr/bin/python3 tools/realism/ladder.py --quadsmc build/release/app/quadsmc "$@"
