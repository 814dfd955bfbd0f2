#!/usr/bin/env bash
# Formats every C++ source of the repository with .clang-format (Debian's clang-format 14: another
# version formats some lines differently, so exactly that one is used).
#   bash scripts/format.sh          rewrites the files in place (clang-format -i)
#   bash scripts/format.sh --check  changes nothing; lists the files that are not formatted and
#                                   exits non-zero if any (ctest style.clang_format)
# The files: `git ls-files '*.cpp' '*.hpp'`, or, outside a git checkout, every .cpp/.hpp of the
# source folders.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=(-i)
case "${1:-}" in
  "") ;;
  --check) mode=(--dry-run --Werror) ;;
  *) echo "usage: scripts/format.sh [--check]" >&2; exit 2 ;;
esac
clang_format="${CLANG_FORMAT:-clang-format-14}"
if ! command -v "$clang_format" >/dev/null 2>&1; then
  echo "format: $clang_format not found (bash scripts/install-deps.sh installs it)" >&2
  exit 1
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else
  mapfile -t files < <(find engine server tools bench fuzz tests -name node_modules -prune -o \
                            -type f \( -name '*.cpp' -o -name '*.hpp' \) -print | sort)
fi
if [ "${mode[0]}" = -i ]; then
  printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$clang_format" -i
  echo "format: ${#files[@]} files formatted"
  exit 0
fi
# --dry-run --Werror prints each unformatted spot as an error; list the files once.
report=$(printf '%s\0' "${files[@]}" | xargs -0 -n 50 "$clang_format" "${mode[@]}" 2>&1 || true)
mapfile -t bad < <(grep -oE '^[^:]+\.(cpp|hpp):[0-9]+:[0-9]+: error' <<<"$report" | cut -d: -f1 | sort -u)
if ((${#bad[@]})); then
  echo "format: ${#bad[@]} of ${#files[@]} files are not as .clang-format has them (bash scripts/format.sh fixes them):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
if [ -n "$report" ]; then  # clang-format failed otherwise (a file it could not read, say)
  echo "$report" >&2
  exit 1
fi
echo "format: all ${#files[@]} files as .clang-format has them"
