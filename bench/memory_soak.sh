#!/usr/bin/env bash
# Memory under sustained input: one tacitd fed perception at HZ (default 1000) for SECONDS
# (default 600), 10 % of it malformed, by tacit-perception-flood over Cyclone DDS on loopback.
# Prints the daemon's RSS and peak RSS (VmRSS / VmHWM from /proc) and the C heap in use (glibc's
# mallinfo2, from the daemon's statistics file, rewritten every 10 s) every 30 s and at the end,
# and its rejects by cause. Usage: bash bench/memory_soak.sh [BUILD_DIR] [SECONDS] [HZ]
set -euo pipefail
build=${1:-build}
seconds=${2:-600}
hz=${3:-1000}
dir=$(mktemp -d /tmp/tacit-soak-XXXXXX)
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT
cat > "$dir/robot.yaml" <<CFG
team: 1
robot: 1
team_size: 3
transport: cyclonedds
domain: 98
mode: tacit
perception: dds
log_level: warn
CFG
"$build/bin/tacitd" --config "$dir/robot.yaml" --stats-file "$dir/stats.json" 2> "$dir/tacitd.log" &
pid=$!
sleep 11  # the first statistics file
"$build/bin/tacit-perception-flood" --robot 1 --hz "$hz" --duration "$seconds" --domain 98 \
  --bad 0.1 > "$dir/flood.out" &
flood=$!
rss() {
  awk '/VmRSS|VmHWM/ {printf "%s %s kB  ", $1, $2}' "/proc/$pid/status"
  python3 -c "import json; m=json.load(open('$dir/stats.json'))['memory']; \
print('heap_in_use %d kB  heap_free %d kB' % (m['heap_in_use_bytes'] // 1024, m['heap_free_bytes'] // 1024))" \
    2>/dev/null || true
}
start=$(date +%s)
echo "t_s  $(rss)"
while kill -0 "$flood" 2>/dev/null; do
  sleep 30
  kill -0 "$pid" || { echo "tacitd died"; exit 1; }
  echo "$(( $(date +%s) - start ))  $(rss)"
done
echo "end  $(rss)"
cat "$dir/flood.out"
kill -TERM "$pid"
wait "$pid"
echo "tacitd exit $?"
python3 -c "import json,sys; s=json.load(open('$dir/stats.json')); print('ticks', s['ticks'], 'rejects', s['rejects'])"
rm -rf "$dir"
