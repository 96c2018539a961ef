#!/usr/bin/env bash
# A throw-away single-node Slurm (Debian's slurmctld, slurmd, munge) for the sweep tests, without systemd:
#   slurm_single_node.sh start DIR   writes DIR/slurm.conf, starts munged, slurmctld and slurmd with their
#                                    pid files, state and logs in DIR, waits for the node; prints the
#                                    SLURM_CONF to export. Exit 77 when this machine cannot (not root, no Slurm).
#   slurm_single_node.sh stop DIR    stops them by pid (also what a failed start leaves).
# Its own ports and munge socket, so a real Slurm or munge on the machine is left alone.
# Unix sockets (munged's, slurmd's step sockets in its spool) live in a short private folder under /tmp
# (its name in DIR/socket_dir), not under DIR: a socket path has at most 108 bytes, and DIR may be deep.
set -uo pipefail
cmd=${1:?start or stop}
dir=$(mkdir -p "${2:?folder}" && cd "$2" && pwd)

stop() {
  for name in slurmd slurmctld munged; do
    f="$dir/$name.pid"
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    if kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null
    fi
    rm -f "$f"
  done
  if [ -s "$dir/socket_dir" ]; then
    sock=$(cat "$dir/socket_dir")
    case "$sock" in /tmp/mcmotion-slurm.*) rm -rf -- "$sock" ;; esac
    rm -f "$dir/socket_dir"
  fi
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "SKIP: a test Slurm needs root (SlurmUser=root)"; exit 77; }
for p in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$p" >/dev/null 2>&1 || [ -x "/usr/sbin/$p" ] || { echo "SKIP: no $p (scripts/install_deps.sh installs Slurm)"; exit 77; }
done
export PATH="$PATH:/usr/sbin"
stop
sock=$(mktemp -d /tmp/mcmotion-slurm.XXXXXX) || { echo "cannot make a socket folder under /tmp" >&2; exit 1; }
printf '%s\n' "$sock" > "$dir/socket_dir"
chmod 755 "$sock"
mkdir -p "$dir/state" "$sock/spool" "$sock/munge"
chown munge:munge "$sock/munge" && chmod 755 "$sock/munge"
[ -s /etc/munge/munge.key ] || runuser -u munge -- mungekey --create >/dev/null
# munged refuses a socket folder others may write to, and runs as the munge user.
runuser -u munge -- munged --socket="$sock/munge/munge.socket" --pid-file="$sock/munge/munged.pid" \
  --log-file="$sock/munge/munged.log" --seed-file="$sock/munge/munged.seed" || {
  echo "munged did not start" >&2
  stop
  exit 1
}
for _ in $(seq 50); do [ -s "$sock/munge/munged.pid" ] && break; sleep 0.1; done
cp "$sock/munge/munged.pid" "$dir/munged.pid"
cpus=$(nproc)
cat > "$dir/slurm.conf" <<CONF
ClusterName=mcmotion-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock/munge/munge.socket
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MailProg=/bin/true
StateSaveLocation=$dir/state
SlurmdSpoolDir=$sock/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=300
NodeName=localhost CPUs=$cpus RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -D -f "$SLURM_CONF" > "$dir/slurmctld.out" 2>&1 &
echo $! > "$dir/slurmctld.pid"
slurmd -D -N localhost -f "$SLURM_CONF" > "$dir/slurmd.out" 2>&1 &
echo $! > "$dir/slurmd.pid"
for _ in $(seq 150); do
  state=$(sinfo -h -N -o %T 2>/dev/null | head -1)
  case "$state" in idle*|mixed*|alloc*) echo "SLURM_CONF=$SLURM_CONF"; exit 0 ;; esac
  sleep 0.2
done
echo "Slurm did not come up (node state '${state:-none}'); logs in $dir" >&2
tail -5 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 2>/dev/null
stop
exit 1
