#!/usr/bin/env bash
# Fuzz a running `gelato serve` against its own OpenAPI spec with schemathesis (docs/serve.md).
# Not part of CI: schemathesis brings its own pytest plugin and pins, so it gets a venv of its own
# (beside the installed gelato: --system-site-packages). Traffic goes to 127.0.0.1 only, the number of
# cases is bounded, and the server this script starts is stopped at the end.
#   bash scripts/schemathesis.sh [MAX_EXAMPLES] [SEED]
set -euo pipefail
examples="${1:-300}"
seed="${2:-1}"
venv="${GELATO_SCHEMATHESIS_VENV:-${TMPDIR:-/tmp}/gelato-schemathesis}"
[ -x "$venv/bin/schemathesis" ] || {
  python3 -m venv --system-site-packages "$venv"
  "$venv/bin/pip" install -q schemathesis
}
log="$(mktemp)"
python3 -m gelato.cli.main serve --port 0 --timeout-s 10 >"$log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null; wait "$server" 2>/dev/null; rm -f "$log"' EXIT
for _ in $(seq 100); do grep -q "ready" "$log" && break; sleep 0.2; done
url="$(head -1 "$log" | cut -d' ' -f3)"
# Every check but positive-data acceptance: a schema-valid body may still be bad input (an instruction
# naming an object the scene lacks is 422), which a schema cannot express.
"$venv/bin/schemathesis" run "$url/openapi.json" --checks all --exclude-checks positive_data_acceptance \
  --max-examples "$examples" --seed "$seed" --request-timeout 30 --workers 1
