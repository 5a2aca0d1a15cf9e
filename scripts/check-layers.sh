#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The architecture as a check (README, "Architecture"): each layer's public headers and sources
# include only the layers below it (a source also its own layer's private headers, src/detail/ and
# src/base/), an outputs/ header reaches nothing of io/ even through other headers, and
# (where the `duplicates` command is installed) no block of six or more lines repeats inside src/
# or include/. Plain grep, so it runs on a fresh clone; `make test` calls it.
#
#   scripts/check-layers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
inc=include/mocapseg
failed=0

# The mocapseg headers `file` includes directly, as paths below include/mocapseg/ (a header is
# named below include/mocapseg/, a source by its path).
includes_of() {
    local file=$1
    [ -f "$file" ] || file=$inc/$1
    sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]mocapseg\/\([^">]*\)[">].*/\1/p' "$file"
}

# The private headers (src/LAYER/X.hpp, included as "LAYER/X.hpp") source `file` includes.
private_includes_of() {
    sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([a-z_]*\/[^"]*\)".*/\1/p' "$1" | grep -v '^mocapseg/' || true
}

# Every mocapseg header `header` reaches, itself excluded.
reach_of() {
    local -A seen=()
    local todo=("$1") h next
    while [ ${#todo[@]} -gt 0 ]; do
        h=${todo[0]}
        todo=("${todo[@]:1}")
        for next in $(includes_of "$h"); do
            if [ -z "${seen[$next]:-}" ]; then
                seen[$next]=1
                todo+=("$next")
            fi
        done
    done
    printf '%s\n' "${!seen[@]}"
}

# What each layer's headers may include directly (a folder name, or a header below include/mocapseg/).
allowed() {
    case $1 in
        error.hpp | result.hpp) echo "" ;;
        detail) echo "detail error.hpp" ;;
        base) echo "base detail error.hpp" ;;
        io) echo "io base detail error.hpp" ;;
        features) echo "features io base detail error.hpp" ;;
        stages) echo "stages result.hpp base detail error.hpp" ;;
        pipeline) echo "pipeline stages features io result.hpp base detail error.hpp" ;;
        eval) echo "eval result.hpp base detail error.hpp" ;;
        outputs) echo "outputs eval pipeline/observer.hpp stages/label_runs.hpp io/motion_format.hpp result.hpp base detail error.hpp" ;;
        mocapseg.hpp) echo "*" ;;
        *) echo "?" ;;
    esac
}

# Reports each mocapseg header that `file` (of `layer`) includes against `rules`.
check_includes() {
    local file=$1 layer=$2 rules=$3 dep rule ok
    for dep in $(includes_of "$file"); do
        ok=0
        for rule in $rules; do
            if [ "$dep" = "$rule" ] || [ "${dep%%/*}" = "$rule" ]; then ok=1; fi
        done
        if [ $ok = 0 ]; then
            echo "check-layers: $file ($layer) includes mocapseg/$dep, which its layer may not use" >&2
            failed=1
        fi
    done
}

while IFS= read -r header; do
    layer=${header%%/*}
    rules=$(allowed "$layer")
    if [ "$rules" = "?" ]; then
        echo "check-layers: $inc/$header is in no known layer" >&2
        failed=1
        continue
    fi
    [ "$rules" = "*" ] && continue
    check_includes "$inc/$header" "$layer" "$rules"
    if [ "$layer" = outputs ]; then
        for dep in $(reach_of "$header"); do
            if [ "${dep%%/*}" = io ]; then
                echo "check-layers: $inc/$header reaches mocapseg/$dep: outputs must not depend on io/" >&2
                failed=1
            fi
        done
    fi
done < <(cd "$inc" && find . -name '*.hpp' | sed 's|^\./||' | sort)

# Sources: src/LAYER/X.cpp (and src/X.cpp for error.hpp and result.hpp) may include what LAYER's
# headers may, and of the private headers only src/detail/, src/base/ and their own layer's.
while IFS= read -r source; do
    relative=${source#src/}
    layer=${relative%%/*}
    [ "$layer" = "$relative" ] && layer=${relative%.cpp}.hpp
    rules=$(allowed "$layer")
    if [ "$rules" = "?" ]; then
        echo "check-layers: $source is in no known layer" >&2
        failed=1
        continue
    fi
    extra=$layer   # src/error.cpp includes error.hpp
    # split reads its input again through the readers, which say where each frame starts.
    [ "$layer" = outputs ] && extra="$extra io/amc.hpp io/asf.hpp io/bvh.hpp"
    check_includes "$source" "$layer" "$rules $extra"
    for dep in $(private_includes_of "$source"); do
        case ${dep%%/*} in
            detail | base | "$layer") ;;
            *)
                echo "check-layers: $source ($layer) includes the private header src/$dep of another layer" >&2
                failed=1
                ;;
        esac
    done
done < <(find src -name '*.cpp' | sort)

# The umbrella header is the stable API: nothing of detail/.
if grep -q '^[[:space:]]*#[[:space:]]*include.*mocapseg/detail/' "$inc/mocapseg.hpp"; then
    echo "check-layers: $inc/mocapseg.hpp includes a detail/ header" >&2
    failed=1
fi

if command -v duplicates >/dev/null; then
    for tree in src include; do
        report=$(duplicates --repo "$PWD/$tree")
        if ! grep -q '^no duplicates' <<<"$report"; then
            echo "check-layers: blocks of six or more lines repeat in $tree/:" >&2
            echo "$report" >&2
            failed=1
        fi
    done
else
    echo "check-layers: 'duplicates' is not installed, so repeated blocks were not looked for" \
         "(run 'duplicates --repo src' and 'duplicates --repo include' where it is)"
fi

[ $failed = 0 ] && echo "check-layers: layers ok"
exit $failed
