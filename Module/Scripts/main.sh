#!/usr/bin/env bash
# The main job: set up, build, and render the bundled default dataset with zoo-render.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash Module/Scripts/setup.sh
mkdir -p build/images
./build/bin/zoo-render --output build/images/default.png --exr build/images/default.exr \
  --stats build/images/default.json
echo "zoovolume: images in $(pwd)/build/images (default.png, default.exr, default.json)"
