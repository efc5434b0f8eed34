#!/usr/bin/env bash
# The tree's one C++ style (.clang-format), applied or checked by tooling.
#
#   scripts/format.sh            # reformat every tracked .cpp/.hpp in place
#   scripts/format.sh --check    # list files that differ from the style; exit 1 if any
#   scripts/format.sh --tidy BUILD_DIR   # clang-tidy naming checks (.clang-tidy) over app/, solver/,
#                                        # render/, report/ with BUILD_DIR's compile_commands.json
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
clang_format="${CLANG_FORMAT:-clang-format}"
command -v "$clang_format" >/dev/null || { echo "error: $clang_format not found (Debian: clang-format)" >&2; exit 2; }

files() {
  if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp'
  else
    find app common solver render report tests bench fuzz -name '*.cpp' -o -name '*.hpp'
  fi
}

case "${1:-}" in
  "") files | xargs "$clang_format" -i ;;
  --check)
    bad=()
    while IFS= read -r f; do
      "$clang_format" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
    done < <(files)
    if ((${#bad[@]})); then
      printf 'not in the .clang-format style (run scripts/format.sh):\n'
      printf '  %s\n' "${bad[@]}"
      exit 1
    fi
    echo "all $(files | wc -l) C++ files follow .clang-format"
    ;;
  --tidy)
    build="${2:?usage: $0 --tidy BUILD_DIR}"
    files | grep -E '^(app|common|solver|render|report)/.*\.cpp$' |
      xargs -P "$(nproc)" -n 4 clang-tidy --quiet -p "$build"
    ;;
  *) echo "usage: $0 [--check | --tidy BUILD_DIR]" >&2; exit 2 ;;
esac
