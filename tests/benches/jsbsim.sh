#!/usr/bin/env bash
# Side by side on this machine: rotorsim's recorded 300 s hover hold against JSBSim 1.3.3
# flying its bundled 300 s of the AH-1S flight-test script (the peer the issue names).
# Prints each run's real-time factor, the medians and their ratio. Needs python3-venv and
# PyPI (JSBSim is installed into target/jsbsim-venv); not part of CI.
#   bash tests/benches/jsbsim.sh [RUNS]
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-5}
venv=target/jsbsim-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import jsbsim" 2>/dev/null || "$venv/bin/pip" install -q jsbsim==1.3.3
cargo build --release -q
mkdir -p target/tmp
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# JSBSim's real-time factor over 300 s of the script (it prints its event notices on stdout
# too; the factor is the last line).
jsb_rtf() {
  "$venv/bin/python" - <<'PY'
import jsbsim, os, time
fdm = jsbsim.FGFDMExec(os.path.dirname(jsbsim.__file__))
fdm.set_debug_level(0)
fdm.load_script('scripts/ah1s_flight_test.xml')
fdm.run_ic()
t0 = time.perf_counter()
while fdm.get_sim_time() < 300.0 and fdm.run():
    pass
print(f"{fdm.get_sim_time() / (time.perf_counter() - t0):.1f}")
PY
}
jsb=() rs=()
for _ in $(seq "$runs"); do
  jsb+=("$(jsb_rtf | tail -n 1)")
  out=target/tmp/jsbsim-side-by-side.csv
  rm -f "$out"
  # rotorsim prints its own real-time factor (the flight, without start-up and trim).
  rs+=("$(./target/release/rotorsim simulate --speed 0 --duration 300 --autopilot hover --out "$out" | sed -n 's/.*real-time factor \([0-9.]*\).*/\1/p')")
  rm -f "$out"
done
j=$(printf '%s\n' "${jsb[@]}" | median)
r=$(printf '%s\n' "${rs[@]}" | median)
echo "JSBSim 1.3.3 AH-1S script, 300 s:           ${jsb[*]} (median ${j}x real time)"
echo "rotorsim simulate --autopilot hover, 300 s: ${rs[*]} (median ${r}x real time, every step recorded)"
awk -v r="$r" -v j="$j" 'BEGIN {printf "ratio rotorsim / JSBSim: %.2f\n", r / j}'
