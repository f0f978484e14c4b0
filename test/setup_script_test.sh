#!/usr/bin/env bash
# scripts/setup.sh against stubs (no root, no network): a copy of the scripts in a scratch "repository"
# whose PATH holds a fake apt-get (holding the dpkg lock for its first tries), dpkg-query and sudo, and
# whose .venv/bin/python is a stub that logs its calls. Usage: setup_script_test.sh SOURCE_DIR
set -uo pipefail
SRC="$1"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
fails=0
check() {  # check NAME CONDITION...
  local name="$1"; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fails=$((fails + 1)); fi
}

make_repo() {  # make_repo DIR: the scripts, stub tools, an installed-looking .venv
  local d="$1"
  mkdir -p "$d/scripts" "$d/stubs" "$d/.venv/bin"
  cp "$SRC/scripts/setup.sh" "$SRC/scripts/requirements.txt" "$d/scripts/"
  cp "$d/scripts/requirements.txt" "$d/.venv/requirements.installed"
  cat > "$d/stubs/dpkg-query" <<STUB
#!/bin/sh
# every package installed unless listed in $d/missing
for p; do :; done
grep -qx "\$p" "$d/missing" 2>/dev/null && exit 1
printf 'install ok installed'
STUB
  cat > "$d/stubs/apt-get" <<STUB
#!/bin/sh
echo "apt-get \$*" >> "$d/apt.calls"
n=\$(cat "$d/lock.tries" 2>/dev/null || echo 0)
if [ "\$n" -gt 0 ]; then
  echo \$((n - 1)) > "$d/lock.tries"
  echo "E: Could not get lock /var/lib/dpkg/lock-frontend. It is held by process 4242 (apt-get)" >&2
  exit 100
fi
exit 0
STUB
  printf '#!/bin/sh\nexec "$@"\n' > "$d/stubs/sudo"
  cat > "$d/.venv/bin/python" <<STUB
#!/bin/sh
echo "python \$*" >> "$d/python.calls"
case "\$*" in *"pip install"*) if [ -f "$d/pip.fails" ]; then echo "ERROR: No matching distribution found for rosbags==0.11.9" >&2; exit 1; fi ;; esac
exit 0
STUB
  chmod +x "$d/stubs/"* "$d/.venv/bin/python"
}
run_setup() {  # run_setup DIR [ENV...]: output in DIR/out, status in DIR/rc
  local d="$1"; shift
  env PATH="$d/stubs:$PATH" BOTLAB_APT_RETRY_S=0.2 "$@" bash "$d/scripts/setup.sh" > "$d/out" 2>&1
  echo $? > "$d/rc"
}

# 1. All there: silent, exit 0, nothing installed.
R="$WORK/quiet"; make_repo "$R"; run_setup "$R"
check "all installed: exit 0" test "$(cat "$R/rc")" = 0
check "all installed: no output" test ! -s "$R/out"
check "all installed: no apt-get" test ! -e "$R/apt.calls"

# 2. A package missing while another apt holds the lock for three tries: waits, then installs.
R="$WORK/lock"; make_repo "$R"; echo xdotool > "$R/missing"; echo 3 > "$R/lock.tries"
run_setup "$R" BOTLAB_APT_LOCK_TIMEOUT=30
check "lock released: exit 0" test "$(cat "$R/rc")" = 0
check "lock released: says it waits" grep -q "waiting up to 30 s" "$R/out"
check "lock released: installs the missing package" grep -q "install .*xdotool" "$R/apt.calls"
check "lock released: apt waits for the dpkg lock itself too" grep -q "DPkg::Lock::Timeout=30" "$R/apt.calls"

# 3. The lock is never released: a bounded wait, then an error showing apt's message.
R="$WORK/held"; make_repo "$R"; echo xdotool > "$R/missing"; echo 1000000 > "$R/lock.tries"
start=$(date +%s)
run_setup "$R" BOTLAB_APT_LOCK_TIMEOUT=2
check "lock held: fails" test "$(cat "$R/rc")" != 0
check "lock held: within the timeout" test $(( $(date +%s) - start )) -le 10
check "lock held: shows apt's error" grep -q "Could not get lock" "$R/out"

# 4. Changed requirements and pip fails: pip's own error is shown, no retry into the system's Python.
R="$WORK/pip"; make_repo "$R"; echo "# changed" >> "$R/scripts/requirements.txt"; touch "$R/pip.fails"
run_setup "$R"
check "pip fails: exit status 1" test "$(cat "$R/rc")" = 1
check "pip fails: pip's error shown" grep -q "No matching distribution" "$R/out"
check "pip fails: only the project's .venv python ran pip" grep -q -- "-m pip install .*-r .*requirements.txt" "$R/python.calls"
check "pip fails: never --break-system-packages" bash -c "! grep -rq -- --break-system-packages '$R/python.calls' '$R/scripts/setup.sh'"

# 5. Every Python package is pinned, and the Python callers go through the project's environment.
check "requirements pinned" bash -c "! grep -vE '^\s*(#|$)' '$SRC/scripts/requirements.txt' | grep -vq '=='"
check "bag2lcm wrapper uses scripts/python.sh" grep -q "scripts/python.sh" "$SRC/src/tools/CMakeLists.txt"
check "bag2lcm_test uses scripts/python.sh" grep -q "python.sh.*bag2lcm_test.py" "$SRC/test/CMakeLists.txt"
check ".venv is git-ignored" grep -qx "/.venv/" "$SRC/.gitignore"
check "scripts run the project's .py files through scripts/python.sh" \
  bash -c "! grep -nE 'python3 +\"?[\$][A-Za-z_{}]+/scripts/[a-z_0-9]+[.]py' '$SRC'/scripts/*.sh"

[ "$fails" -eq 0 ] && echo "setup_script_test: all passed" || echo "setup_script_test: $fails failed"
[ "$fails" -eq 0 ]
