#!/usr/bin/env bash
# Writes presets/<name>.yaml for every sensor preset (include/plane_ground/sensor_presets.h) from
# the code, through plane_ground_segment --print-config --sensor-preset NAME, with the sensor and
# its sources on top. Run after changing a preset; test_presets fails while a file and the code
# disagree.
set -euo pipefail
cd "$(dirname "$0")/.."
tool=build/bin/plane_ground_segment
[ -x "$tool" ] || scripts/build.sh
mkdir -p presets
"$tool" --list-presets | while IFS= read -r line; do
  case "$line" in
    " "*) continue ;;  # a source line, read below with its preset
  esac
  name=${line%% *}
  source_line=$("$tool" --list-presets | grep -A1 "^$name " | tail -1 | sed 's/^ *source: //')
  {
    echo "# plane_ground sensor preset '$name': $(echo "$line" | cut -c11- | sed 's/  */ /g')"
    echo "# Figures: $source_line"
    echo "# Use: plane_ground_segment --sensor-preset $name, or --config this file; written by"
    echo "# scripts/write_presets.sh from include/plane_ground/sensor_presets.h (do not edit by hand)."
    "$tool" --print-config --sensor-preset "$name"
  } > "presets/$name.yaml"
done
ls presets
