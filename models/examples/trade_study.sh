#!/bin/sh
# trade_study.sh: the paper's mount trade study on the SIMPLE template (docs/mountlib.md).
# The 350 lb cabinet on 4 base mounts (87.5 lbf each): for each of four mount families, the
# library part whose Eq. 11 natural frequency lies in that family's band (simple mounts list
# --weight 350 --count 4 --frequency LO-HI --load 87.5; the first match), put into both the
# base and the sway mount types (simple run --mount base=PART --mount sway=PART), run with the
# template's default shock, and summarised: peak |cg acceleration| (g) per direction, the
# excursion envelope (in, min/max of every point's relative displacement) and the bottoming
# and topping counts summed over the mounts.
# Usage: sh models/examples/trade_study.sh [SIMPLE_BINARY] [OUT_DIR]
# The parts are REPRESENTATIVE library parts (mountlib/generate), not a vendor's data.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
simple=${1:-${SIMPLE:-}}
if [ -z "$simple" ]; then
    # an installed simple, else the checkout's own build
    if command -v simple >/dev/null 2>&1; then simple=simple; else simple="$root/build/simple"; fi
fi
# a binary that does not run would make every family "(none in band)", and exit 0
if ! "$simple" --version >/dev/null 2>&1; then
    echo "trade_study.sh: cannot run '$simple': give the simple binary as the first argument" \
        "(build/simple in a built checkout)" >&2
    exit 2
fi
out=${2:-${TMPDIR:-/tmp}/simple-trade-study}
mkdir -p "$out"
model="$root/models/simple/simple.xmile"

echo "| family | band (Hz) | part | fn (Hz) | strokes c/t (in) | peak cg accel x/y/z (g) | excursion x (in) | excursion y (in) | excursion z (in) | bottoming | topping |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for row in "helical-wire-rope 6.3-6.7" "compact-wire-rope 6.8-7.2" "elastomeric 12-13" \
           "arch 9.5-10.5"; do
    set -- $row
    kind=$1 band=$2
    line=$("$simple" mounts list --kind "$kind" --weight 350 --count 4 --frequency "$band" \
           --load 87.5 | sed -n 2p)
    if [ -z "$line" ]; then
        echo "| $kind | $band | (none in band) | | | | | | | | |"
        continue
    fi
    part=$(echo "$line" | awk '{print $1}')
    fn=$(echo "$line" | awk '{print $NF}')
    strokes=$(echo "$line" | awk '{print $5 "/" $6}')
    "$simple" run "$model" --mount base="$part" --mount sway="$part" \
        --vars "cg acceleration,excursion max,excursion min,bottoming count,topping count" \
        -o "$out/$part.csv" >/dev/null
    awk -F, -v kind="$kind" -v band="$band" -v part="$part" -v fn="$fn" -v st="$strokes" '
        NR == 1 { for (i = 2; i <= NF; i++) { if ($i ~ /^bottoming count/) b[i] = 1;
                                              if ($i ~ /^topping count/) t[i] = 1 } next }
        { for (i = 2; i <= 4; i++) { a = $i < 0 ? -$i : $i; if (a > pk[i]) pk[i] = a }
          for (i = 5; i <= 10; i++) last[i] = $i
          nb = 0; nt = 0
          for (i in b) nb += $i
          for (i in t) nt += $i }
        END { printf "| %s | %s | %s | %s | %s | %.2f / %.2f / %.2f | %.2f to %.2f | %.2f to %.2f | %.2f to %.2f | %d | %d |\n",
                     kind, band, part, fn, st, pk[2], pk[3], pk[4], last[8], last[5],
                     last[9], last[6], last[10], last[7], nb, nt }' "$out/$part.csv"
done
