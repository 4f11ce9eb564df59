# Shell helpers of the scripts that start cluster processes (sourced; needs $build, the build
# directory, for wait_updates_settle).

# wait_port FILE PID NAME: until FILE (a --port_file) is written; fails, naming NAME, if the
# process PID exits first or nothing comes within 10 s.
wait_port() {
  for _ in $(seq 200); do
    [[ -s $1 ]] && return 0
    kill -0 "$2" 2>/dev/null || { echo "$(basename "$0"): $3 exited; see its log" >&2; return 1; }
    sleep 0.05
  done
  echo "$(basename "$0"): $3 did not start" >&2; return 1
}

# field NAME < JSON: the first number of the field NAME (quoted or not, as mpdqnctl --json and
# the binaries' summary files write them).
field() { sed -n "s/.*\"$1\": *\"\{0,1\}\([0-9.e+-]*\).*/\1/p" | head -1; }

# wait_updates_settle TARGET [mpdqnctl flags...]: until the learner's update count stops moving
# (it has run the updates it owed), at most 60 s.
wait_updates_settle() {
  local target=$1 last=-1 now
  shift
  for _ in $(seq 120); do
    now=$("$build/tools/ctl/mpdqnctl" status --json --target "$target" "$@" | field updates)
    [[ $now == "$last" ]] && break
    last=$now
    sleep 0.5
  done
}
