#!/usr/bin/env bash
# The planner under load (issue 17, part 6): one `plan3d serve planner`, then CLIENTS client
# processes (bench_load_client) on loopback that send their REQUESTS each at the same moment: a
# mix of small real plans (builtin:house, 300 candidates, a 120 x 90 camera, 150 m) and malformed
# ones (NaN numbers, an unknown scene, paths outside the data folder, over --max-cost, an unknown
# method, oversized strings and sequences); two clients leave right after sending (one cleanly,
# one abruptly). Every request of the others must be answered (ok, busy or an error of its kind);
# then the planner must still run and plan one more real request. The planner's RSS is read from
# /proc: idle, after one real plan, sampled during the load, its peak (VmHWM), and after.
# Writes docs/results/load.txt; exits non-zero, saying which, on a missing or unexpected reply,
# a dead planner, or a peak RSS above PEAK_LIMIT_MB (default: twice the peak of one plan alone).
#   bench/load.sh     (CLIENTS=50 REQUESTS=4 ROS_DOMAIN_ID=71 TIMEOUT_S=900 PEAK_LIMIT_MB=... OUT=out/load
#                      RESULTS=docs/results/load.txt)
# TIMEOUT_S: how long a client waits for its replies (the queue's 17 small plans take minutes).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
clients=${CLIENTS:-50} per=${REQUESTS:-4}
export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-71}
out=${OUT:-out/load} results=${RESULTS:-docs/results/load.txt} timeout_s=${TIMEOUT_S:-900}
rm -rf "$out"
mkdir -p "$out/data" "$out/clients"
# Copies of the binaries: a rebuild while this runs must not change what is measured.
cp build/bin/plan3d build/bin/bench_load_client "$out/"
plan3d=$out/plan3d client=$out/bench_load_client
started=$(date -u +%Y-%m-%dT%H:%MZ)
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- services common tools bench || echo "+changes")
load_before=$(cut -d' ' -f1 /proc/loadavg)

# Half the requests real, half malformed (each client: real, malformed, real, malformed).
mix=(small nan_budget small unknown_scene small scene_outside small over_cost small unknown_method
     small huge_options small huge_scene_name small many_zones small many_flown small map_outside
     small bad_json small nan_start)
leave_clean=7 leave_abrupt=33  # these clients leave before their replies

$plan3d serve planner --local-scoring --data-dir "$out/data" > "$out/planner.log" 2>&1 &
planner=$!
sampler=
cleanup() {
  [ -n "$sampler" ] && kill "$sampler" 2>/dev/null || true
  kill "$planner" 2>/dev/null || true
}
trap cleanup EXIT
kb() { awk -v k="$1:" '$1 == k {print $2}' "/proc/$planner/status"; }
for _ in $(seq 600); do grep -q "serving plan3d/plan" "$out/planner.log" && break; sleep 0.1; done
grep -q "serving plan3d/plan" "$out/planner.log" || { echo "load: the planner did not start" >&2; exit 1; }
sleep 2
idle_rss=$(kb VmRSS)

# One real plan alone: the reference latency and the RSS of one plan.
$client --client alone --requests small --out "$out/alone.jsonl" > "$out/alone.log" 2>&1 ||
  { echo "load: the first real plan failed: $(cat "$out/alone.log")" >&2; exit 1; }
one_rss=$(kb VmRSS) one_hwm=$(kb VmHWM)

# The load: every client matches the service, says ready, and all send at the go.
( while kill -0 "$planner" 2>/dev/null; do
    echo "$(date +%s.%N) $(kb VmRSS)" >> "$out/rss.txt"; sleep 0.2
  done ) &
sampler=$!
pids=()
for i in $(seq 0 $((clients - 1))); do
  kinds=()
  for j in $(seq 0 $((per - 1))); do kinds+=("${mix[$(((per * i + j) % ${#mix[@]}))]}"); done
  leave=()
  [ "$i" = "$leave_clean" ] && leave=(--leave clean)
  [ "$i" = "$leave_abrupt" ] && leave=(--leave abrupt)
  $client --client "c$i" --requests "$(IFS=,; echo "${kinds[*]}")" --out "$out/clients/c$i.jsonl" \
    --ready "$out/clients/c$i.ready" --go "$out/go" --timeout "$timeout_s" "${leave[@]}" > "$out/clients/c$i.log" 2>&1 &
  pids+=($!)
done
for _ in $(seq 3000); do
  [ "$(find "$out/clients" -name '*.ready' | wc -l)" -ge "$clients" ] && break
  sleep 0.1
done
ready=$(find "$out/clients" -name '*.ready' | wc -l)
t_go=$(date +%s.%N)
touch "$out/go"
failed_clients=()
for i in "${!pids[@]}"; do wait "${pids[$i]}" || failed_clients+=("c$i"); done
t_done=$(date +%s.%N)
peak_hwm=$(kb VmHWM || echo 0) after_rss=$(kb VmRSS || echo 0)

# Still serving: one more real plan.
alive=1
kill -0 "$planner" 2>/dev/null || alive=0
final=1
$client --client after --requests small --out "$out/after.jsonl" > "$out/after.log" 2>&1 || final=0
final_rss=$(kb VmRSS || echo 0)
kill "$sampler" 2>/dev/null || true
sampler=

python3 - "$out" "$results" "$clients" "$per" "$ready" "$started $commit" "$load_before" "$(nproc)" \
  "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')" "$idle_rss" "$one_rss" "$one_hwm" \
  "$peak_hwm" "$after_rss" "$final_rss" "$alive" "$final" "$t_go" "$t_done" "${PEAK_LIMIT_MB:-0}" \
  "${failed_clients[*]:-}" <<'PY'
import glob, json, os, sys
(out, results, clients, per, ready, started, load_before, cores, model, idle_rss, one_rss, one_hwm, peak_hwm,
 after_rss, final_rss, alive, final, t_go, t_done, peak_limit, failed_clients) = sys.argv[1:]
mb = lambda kb: int(kb or 0) / 1024.0
rows = []
for f in sorted(glob.glob(f"{out}/clients/*.jsonl")):
    rows += [json.loads(l) for l in open(f)]
logs = {os.path.basename(f)[:-4] for f in glob.glob(f"{out}/clients/*.log")}
wrote = {r["client"] for r in rows}
no_file = sorted(logs - wrote)  # a client that died before writing its outcomes
alone = [json.loads(l) for l in open(f"{out}/alone.jsonl")]
after = [json.loads(l) for l in open(f"{out}/after.jsonl")] if os.path.exists(f"{out}/after.jsonl") else []
samples = [l.split() for l in open(f"{out}/rss.txt") if len(l.split()) == 2]
t0 = float(t_go)
during = [int(s[1]) for s in samples if float(s[0]) >= t0 and float(s[0]) <= float(t_done)]

def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))] if v else float("nan")

answered = [r for r in rows if r["outcome"] in ("ok", "busy", "error")]
missing = [r for r in rows if r["outcome"] == "missing"]
abandoned = [r for r in rows if r["outcome"] == "abandoned"]
unexpected = [r for r in answered if not r["expected"]]
problems = []
if int(ready) < int(clients): problems.append(f"only {ready} of {clients} clients matched the service")
for r in missing: problems.append(f"no reply: client {r['client']} request {r['index']} ({r['kind']})")
for r in unexpected: problems.append(f"unexpected reply: client {r['client']} request {r['index']} ({r['kind']}): {r['outcome']}: {r['error'][:160]}")
for c in no_file: problems.append(f"client {c} wrote no outcomes (crashed?)")
for c in failed_clients.split():
    if not any(r["client"] == c and (r["outcome"] == "missing" or not r["expected"]) for r in rows) and c not in no_file:
        problems.append(f"client {c} exited non-zero with every reply as expected (see {out}/clients/{c}.log)")
if alive != "1": problems.append("the planner was not running after the load")
if final != "1" or not after or after[0]["outcome"] != "ok": problems.append("the planner did not plan a real request after the load")
# Bounded: the queue holds 16 requests, the request reader 64 unread; the plans run one at a time.
limit = float(peak_limit) if float(peak_limit) > 0 else 2 * mb(one_hwm)
# The kernel records VmHWM lazily (when RSS is about to fall), so a sample can be above it.
peak = max([int(peak_hwm or 0)] + during)
if mb(peak) > limit:
    problems.append(f"peak RSS {mb(peak):.0f} MB above the bound {limit:.0f} MB")
planner_log = open(f"{out}/planner.log").read()
lost_replies = planner_log.count("lost: client reader gone")
left_queued = planner_log.count("dropped: its client left")
left_unread = planner_log.count("(the client left)")

lines = [
    f"# The planner under load (bench/load.sh; CLIENTS={clients} REQUESTS={per}, ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID')},",
    f"# deploy/cyclonedds/loopback.xml). Run {started.split()[0]} (commit {started.split()[1]}) on {cores} cores ({model}),",
    "# shared with other builds:",
    f"# 1-min load average {load_before} before the run. {clients} client processes x {per} requests, sent at one go;",
    "# a small real plan is builtin:house, 300 candidates, 120x90 camera, 150 m (tests/dds/small_request.hpp).",
    "# Latency: from a client's send to its reply, per request. Planner: plan3d serve planner --local-scoring",
    "# --data-dir D (max_queued 16, max_per_client 4, max_cost 2e13: the defaults).",
    "",
    f"requests {len(rows)}  answered {len(answered)}  missing {len(missing)}  unexpected {len(unexpected)}  "
    f"abandoned (client left before its reply) {len(abandoned)}",
    f"load lasted {float(t_done) - t0:.1f} s from the go to the last client's exit",
    "",
    "outcome     count   p50_s    p99_s    max_s",
]
for o in ("ok", "busy", "error"):
    lat = [r["latency_s"] for r in answered if r["outcome"] == o]
    if lat:
        lines.append(f"{o:<10} {len(lat):>6} {pct(lat, 0.5):>8.3f} {pct(lat, 0.99):>8.3f} {max(lat):>8.3f}")
lines += ["", "kind              sent     ok   busy  error  p50_s    p99_s"]
kinds = []
for r in rows:
    if r["kind"] not in kinds: kinds.append(r["kind"])
for k in kinds:
    rk = [r for r in rows if r["kind"] == k]
    lat = [r["latency_s"] for r in rk if r["outcome"] in ("ok", "busy", "error")]
    n = lambda o: sum(r["outcome"] == o for r in rk)
    lines.append(f"{k:<16} {len(rk):>5} {n('ok'):>6} {n('busy'):>6} {n('error'):>6} {pct(lat, 0.5):>8.3f} {pct(lat, 0.99):>8.3f}")
lines += [
    "",
    f"one small real plan alone, before the load: {alone[0]['latency_s']:.3f} s; after the load: "
    + (f"{after[0]['latency_s']:.3f} s ({after[0]['outcome']})" if after else "no reply"),
    f"planner log: {lost_replies} replies lost (client reader gone); of the leavers' requests {left_queued} dropped "
    f"unplanned from the queue, {left_unread} refused on arrival (client gone already)",
    "",
    "planner RSS (MB, /proc/PID/status)",
    f"idle after start (VmRSS)           {mb(idle_rss):8.1f}",
    f"after one real plan (VmRSS)        {mb(one_rss):8.1f}",
    f"peak up to then (VmHWM)            {mb(one_hwm):8.1f}",
    f"during the load, sampled max       {mb(max(during) if during else 0):8.1f}",
    f"peak of the whole run (VmHWM)      {mb(peak_hwm):8.1f}",
    f"peak (the larger of the two above) {mb(peak):8.1f}",
    f"after the load (VmRSS)             {mb(after_rss):8.1f}",
    f"after the last plan (VmRSS)        {mb(final_rss):8.1f}",
    f"bound on the peak                  {limit:8.1f}   ("
    + ("PEAK_LIMIT_MB" if float(peak_limit) > 0 else "twice the peak of one plan alone") + ")",
    "",
    "result: " + ("ok" if not problems else "FAILED"),
] + [f"  {p}" for p in problems]
text = "\n".join(lines) + "\n"
tmp = results + ".tmp"
os.makedirs(os.path.dirname(results), exist_ok=True)
with open(tmp, "w") as f:
    f.write(text)
os.replace(tmp, results)
print(text, end="")
sys.exit(1 if problems else 0)
PY
