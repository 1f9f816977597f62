#!/usr/bin/env bash
# A real Slurm cluster of one node on this machine: installs Debian's slurm-wlm and munge when
# missing, writes a slurm.conf for localhost, starts munged, slurmctld and slurmd, and
# submits the sbatch array script of docs/farm.md with --wait:
#   1. a 3-task array over one animation: the union of its outputs must equal one unsharded
#      run, byte for byte;
#   2. a one-model-per-task array (3 tasks, 3 models, --inputs): each task's image must equal
#      that model rendered alone.
# Then it stops the daemons. Run by .ci/run (through scripts/test.sh); runnable by hand as root.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "slurm-test: installing ${missing[*]}" >&2
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cargo build --quiet --bin lightshow
bin="$repo/target/debug"

work=$(mktemp -d /tmp/lightshow-slurm.XXXXXX)
chmod 755 "$work"
host=$(hostname -s)
cpus=$(nproc)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
mkdir -p "$work/state" "$work/spool" "$work/munge"
conf="$work/slurm.conf"
cat >"$conf" <<EOF
ClusterName=lightshow
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$conf"

munge_key="$work/munge/munge.key"
dd if=/dev/urandom of="$munge_key" bs=1024 count=1 status=none
chmod 400 "$munge_key"
socket="$work/munge/munge.socket"
stop() {
  set +e
  scancel --quiet --user="$(id -un)" 2>/dev/null
  [ -f "$work/slurmd.pid" ] && $sudo kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [ -f "$work/slurmctld.pid" ] && $sudo kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
  [ -f "$work/munged.pid" ] && $sudo kill "$(cat "$work/munged.pid")" 2>/dev/null
  sleep 1
}
fail() {
  echo "slurm-test: $*" >&2
  for log in "$work"/munged.log "$work"/slurmctld.log "$work"/slurmd.log; do
    [ -f "$log" ] && { echo "--- $log (last 20 lines)" >&2; tail -20 "$log" >&2; }
  done
  stop
  exit 1
}
trap stop EXIT

$sudo munged --force --key-file="$munge_key" --socket="$socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge/seed" || fail "munged did not start"
# slurmctld and slurmd reach munged through the socket its plugin is told of.
echo "AuthInfo=socket=$socket" >>"$conf"
$sudo slurmctld -f "$conf" || fail "slurmctld did not start"
$sudo slurmd -f "$conf" -N "$host" || fail "slurmd did not start"
for _ in $(seq 1 60); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "${state:-}" = "idle" ] || fail "the node did not come up (state: ${state:-none})"
echo "slurm-test: a one-node cluster on $host is up" >&2

# The sbatch script exactly as docs/farm.md gives it, its model, frames and size overridden
# through the variables it reads, its resources cut to this machine.
script="$work/lightshow.sbatch"
awk '/^## Slurm job array/ {on = 1} on && /^```sh$/ {grab = 1; next} grab && /^```$/ {exit} grab' \
  docs/farm.md >"$script"
grep -q '^#SBATCH --array' "$script" || fail "no sbatch script found in docs/farm.md"
export PATH="$bin:$PATH"

run_dir="$work/animation"
mkdir -p "$run_dir"
cp -r tests/data/gltf/RiggedSimple "$run_dir/models"
(
  cd "$run_dir"
  MODEL=models/glTF-Binary/RiggedSimple.glb FRAMES=0..8 WIDTH=96 HEIGHT=64 \
    sbatch --wait --array=0-2 --cpus-per-task=1 --mem=512M "$script" >/dev/null
) || fail "the animation array failed: $(cat "$run_dir"/lightshow_*.out 2>/dev/null)"
lightshow render "$run_dir/models/glTF-Binary/RiggedSimple.glb" -o "$work/whole/{model}_{frame:04}.png" \
  --frames 0..8 --fps 24 --width 96 --height 64 >/dev/null
for k in 0 1 2; do
  grep -q "shard $k/3: wrote 3 image(s)" "$run_dir"/lightshow_*_"$k".out ||
    fail "task $k did not render its shard: $(cat "$run_dir"/lightshow_*_"$k".out)"
done
diff -r "$work/whole" "$run_dir/out" || fail "the array's union differs from one run"
echo "slurm-test: a 3-task array over 9 frames equals one run ($(ls "$run_dir/out" | wc -l) images)" >&2

per_model="$work/per-model"
mkdir -p "$per_model"
for m in BoxTextured/glTF-Binary/BoxTextured.glb RiggedSimple/glTF-Binary/RiggedSimple.glb \
         AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb; do
  echo "$repo/tests/data/gltf/$m"
done >"$per_model/models.txt"
cat >"$per_model/one-model.sbatch" <<'EOF'
#!/bin/bash
#SBATCH --job-name=lightshow-models
#SBATCH --output=lightshow_%A_%a.out
srun lightshow render --inputs models.txt -o "out/{model}.png" --width 96 --height 64
EOF
(cd "$per_model" && sbatch --wait --array=0-2 --cpus-per-task=1 --mem=512M one-model.sbatch >/dev/null) ||
  fail "the one-model-per-task array failed: $(cat "$per_model"/lightshow_*.out 2>/dev/null)"
while read -r model; do
  name=$(basename "$model" .glb)
  lightshow render "$model" -o "$work/alone/$name.png" --width 96 --height 64 >/dev/null
  cmp "$work/alone/$name.png" "$per_model/out/$name.png" || fail "task for $name differs from it rendered alone"
done <"$per_model/models.txt"
echo "slurm-test: a 3-task array over 3 models wrote each as it renders alone" >&2
trap - EXIT
stop
rm -rf "$work"
