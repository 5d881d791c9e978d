#!/usr/bin/env bash
# Fails when any C++ file of the tree is not clang-format clean (.clang-format at the root).
# Fix with: clang-format -i $(git ls-files '*.h' '*.cc')
set -euo pipefail
root=${1:-$(git rev-parse --show-toplevel)}
cd "$root"
mapfile -t files < <(find nav hw maps server tests -type f \( -name '*.h' -o -name '*.cc' \) | sort)
if [ ${#files[@]} -eq 0 ]; then
  echo "no C++ files found under $root" >&2
  exit 1
fi
if ! clang-format --dry-run --Werror "${files[@]}"; then
  echo "clang-format: the files above are not formatted; run clang-format -i on them" >&2
  exit 1
fi
echo "clang-format: ${#files[@]} files clean"
