#!/usr/bin/env bash
# The algorithm libraries' unit tests must not load LCM or OpenCV's GUI/video modules: if one of them does,
# an algorithm library picked up an adapter dependency. Usage: layering_test.sh BIN_DIR test1 test2 ...
set -euo pipefail
bin=$1; shift
status=0
for t in "$@"; do
  exe="$bin/$t"
  [ -x "$exe" ] || { echo "layering_test: $exe is not built" >&2; status=1; continue; }
  bad=$(ldd "$exe" | grep -oE 'liblcm\.so[^ ]*|libopencv_(highgui|videoio)[^ ]*' | sort -u | tr '\n' ' ' || true)
  if [ -n "$bad" ]; then
    echo "layering_test: $t loads $bad" >&2
    status=1
  else
    echo "layering_test: $t: no LCM, no OpenCV GUI/video"
  fi
done
exit $status
