#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The architecture as a check (README, "Architecture"): each layer's public headers include only
# the layers below it, an outputs/ header reaches nothing of io/ even through other headers, and
# (where the `duplicates` command is installed) no block of six or more lines repeats inside src/
# or include/. Plain grep, so it runs on a fresh clone; `make test` calls it.
#
#   scripts/check-layers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
inc=include/mocapseg
failed=0

# The mocapseg headers `header` includes directly, as paths below include/mocapseg/.
includes_of() {
    sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]mocapseg\/\([^">]*\)[">].*/\1/p' "$inc/$1"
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
        io) echo "io detail error.hpp" ;;
        features) echo "features io detail error.hpp" ;;
        stages) echo "stages result.hpp detail error.hpp" ;;
        pipeline) echo "pipeline stages features io result.hpp detail error.hpp" ;;
        eval) echo "eval result.hpp detail error.hpp" ;;
        outputs) echo "outputs eval pipeline/observer.hpp result.hpp detail error.hpp" ;;
        mocapseg.hpp) echo "*" ;;
        *) echo "?" ;;
    esac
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
    for dep in $(includes_of "$header"); do
        ok=0
        for rule in $rules; do
            if [ "$dep" = "$rule" ] || [ "${dep%%/*}" = "$rule" ]; then ok=1; fi
        done
        if [ $ok = 0 ]; then
            echo "check-layers: $inc/$header ($layer) includes mocapseg/$dep, which its layer may not use" >&2
            failed=1
        fi
    done
    if [ "$layer" = outputs ]; then
        for dep in $(reach_of "$header"); do
            if [ "${dep%%/*}" = io ]; then
                echo "check-layers: $inc/$header reaches mocapseg/$dep: outputs must not depend on io/" >&2
                failed=1
            fi
        done
    fi
done < <(cd "$inc" && find . -name '*.hpp' | sed 's|^\./||' | sort)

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
