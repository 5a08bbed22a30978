#!/bin/bash
# The premise scan of docs/reproduction.md ("What was tried"): 32 bodies (servo class x
# stance height x sag x stance length x Cartesian swing arc), 100 s at theta' 0.6/1.0/1.4 deg,
# one line per run with the maintained gaits and the premise diagnostics of `quadgait run`.
# Usage: tools/premise_scan.sh [QUADGAIT_BINARY] > scan.txt
# The binary: the argument, else $QUADGAIT_BIN, else this checkout's release build (tools/qg.py,
# which says so in one error: line, exit 2, where there is none).
set -euo pipefail
qg=$(python3 "$(dirname "$0")/qg.py" ${1:+--quadgait "$1"})
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$qg" robot --write "$dir" > /dev/null
for servo in spring position_loop; do
  for height in 105 115; do
    for sag in 10 15; do
      for length in 40 60; do
        for arc in 10 14; do
          name="${servo}_h${height}_sag${sag}_L${length}_arc${arc}"
          sed -e "s/^model = \"spring\"/model = \"$servo\"/" \
              -e "s/^swing_shape = .*/swing_shape = \"cartesian\"/" \
              -e "s/^swing_clearance_mm = .*/swing_clearance_mm = $arc/" \
              -e "s/^stance_height_mm = .*/stance_height_mm = $height/" \
              -e "s/^stance_sag_mm = .*/stance_sag_mm = $sag/" \
              -e "s/^stance_length_front_mm = .*/stance_length_front_mm = $length/" \
              -e "s/^stance_length_hind_mm = .*/stance_length_hind_mm = $length/" \
              "$dir/robot.toml" > "$dir/$name.toml"
          for theta in 0.6 1.0 1.4; do
            out=$("$qg" run --robot "$dir/$name.toml" --duration-s 100 --theta-deg "$theta")
            echo "$name theta'=$theta | $(echo "$out" | grep -E '^  [a-z]' | tr -s ' ' | tr '\n' ';')" \
                 "| $(echo "$out" | grep -E '^(swing toe|mid-swing|duty factor)' | tr '\n' '|')"
          done
        done
      done
    done
  done
done
