#!/usr/bin/env bash
# Regenerates tests/golden/<robot>/{reproduction.json,report.md} from a built CLI (default:
# build-test/apps/motobalance/motobalance). Run it only for an intended change of the outputs, and
# review the diff before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
cli="${1:-build-test/apps/motobalance/motobalance}"
[[ -x "$cli" ]] || { echo "update-golden: no CLI at $cli (build first, or give its path)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for robot in robots/*.toml; do
  name="$(basename "$robot" .toml)"
  "$cli" reproduce --no-figures --robot "$robot" --out "$tmp/$name" > /dev/null
  mkdir -p "tests/golden/$name"
  cp "$tmp/$name/reproduction.json" "$tmp/$name/report.md" "tests/golden/$name/"
done
echo "update-golden: tests/golden/ regenerated from $cli"
