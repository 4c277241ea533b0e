#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for trying the sbatch templates and for the
# integration test (tests/slurm.rs):
#
#   scripts/slurm/local_cluster.sh start    # install if missing, configure, start, wait for the node
#   scripts/slurm/local_cluster.sh status   # is it up? (exit 0 if every daemon runs)
#   scripts/slurm/local_cluster.sh stop     # cancel jobs, stop the daemons it started, remove its folder
#   scripts/slurm/local_cluster.sh env      # the line to eval: export SLURM_CONF=...
#
# `start` prints `export SLURM_CONF=<dir>/slurm.conf` on stdout (everything else goes to
# stderr), so `eval "$(scripts/slurm/local_cluster.sh start)"` makes sbatch, squeue and sinfo
# talk to this cluster. Starting it twice is harmless (the second start finds it running).
#
# What it does:
# - Installs Debian's `slurm-wlm` and `munge` with apt-get (from the Debian mirror only) if
#   slurmctld, slurmd, sbatch or munged is missing. Needs root (or passwordless sudo). While
#   installing, a temporary /usr/sbin/policy-rc.d keeps the packages from starting their
#   system services; it is removed afterwards (unless one was there already).
# - Everything else lives in one folder, $NUDGE_SLURM_DIR (default /tmp/nudge-slurm-$UID):
#   a generated munge key, munged's socket, slurm.conf, state, spool, logs and pid files.
#   Nothing under /etc is changed; the system's own munge key and services are not used.
# - slurm.conf: one node (this host's short name, address 127.0.0.1) with this machine's CPUs
#   (nproc) and 90 % of its memory, one partition `nudge`, ProctrackType=proctrack/linuxproc,
#   TaskPlugin=task/none, SelectType=select/cons_tres (CR_CPU), no cgroups, no accounting,
#   kill_invalid_depend (a job whose dependency failed is cancelled rather than left pending).
# - Starts munged, slurmctld and slurmd directly (there is no systemd) and waits (at most
#   $NUDGE_SLURM_WAIT seconds, default 60) until sinfo shows the node idle.
# - `stop` cancels every job, waits for them to end (bounded), kills exactly the daemons whose
#   pid files it wrote (TERM, then KILL after 10 s), and removes the folder.
#
# Environment: NUDGE_SLURM_DIR (the folder), NUDGE_SLURM_CTLD_PORT / NUDGE_SLURM_SLURMD_PORT
# (default 6817 / 6818; the test picks free ones), NUDGE_SLURM_WAIT (seconds, default 60).
set -euo pipefail

dir="${NUDGE_SLURM_DIR:-/tmp/nudge-slurm-$(id -u)}"
ctld_port="${NUDGE_SLURM_CTLD_PORT:-6817}"
slurmd_port="${NUDGE_SLURM_SLURMD_PORT:-6818}"
wait_s="${NUDGE_SLURM_WAIT:-60}"
conf="$dir/slurm.conf"
node="$(hostname -s)"

say() { echo "local_cluster: $*" >&2; }
die() { say "error: $*"; exit 1; }

as_root() {
    if [[ "$(id -u)" == 0 ]]; then "$@"
    elif command -v sudo > /dev/null && sudo -n true 2> /dev/null; then sudo -n "$@"
    else die "installing slurm-wlm and munge needs root (or passwordless sudo); run: apt-get install -y slurm-wlm munge"
    fi
}

have_packages() {
    command -v slurmctld > /dev/null && command -v slurmd > /dev/null && command -v sbatch > /dev/null && command -v munged > /dev/null
}

install() {
    have_packages && return 0
    command -v apt-get > /dev/null || die "slurmctld/slurmd/sbatch/munged are missing and there is no apt-get to install slurm-wlm and munge"
    say "installing slurm-wlm and munge (apt-get, Debian mirror)"
    local policy=/usr/sbin/policy-rc.d ours=0
    if [[ ! -e "$policy" ]]; then
        # Keep the packages' postinst scripts from starting system-wide munge/slurm services.
        printf '#!/bin/sh\nexit 101\n' | as_root tee "$policy" > /dev/null
        as_root chmod 755 "$policy"
        ours=1
    fi
    local rc=0
    {
        export DEBIAN_FRONTEND=noninteractive
        if ! as_root apt-get install -y -q --no-install-recommends slurm-wlm munge >&2; then
            as_root apt-get update -q >&2 && as_root apt-get install -y -q --no-install-recommends slurm-wlm munge >&2
        fi
    } || rc=$?
    if [[ "$ours" == 1 ]]; then as_root rm -f "$policy"; fi
    [[ "$rc" == 0 ]] || die "apt-get install slurm-wlm munge failed (exit $rc; it needs the network to the Debian mirror)"
    have_packages || die "apt-get installed slurm-wlm and munge but slurmctld/slurmd/sbatch/munged are still not on PATH"
}

alive() { # alive PIDFILE: the process it names runs
    [[ -s "$1" ]] && kill -0 "$(cat "$1")" 2> /dev/null
}

running() {
    alive "$dir/run/munged.pid" && alive "$dir/run/slurmctld.pid" && alive "$dir/run/slurmd.pid"
}

export_line() { echo "export SLURM_CONF=$conf"; }

write_conf() {
    local cpus mem_mb
    cpus="$(nproc)"
    mem_mb="$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)"
    cat > "$conf" << EOF
# Written by scripts/slurm/local_cluster.sh: a single-node cluster on localhost.
ClusterName=nudge
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state/ctld
SlurmdSpoolDir=$dir/state/slurmd
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=kill_invalid_depend
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MailProg=/bin/true
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=nudge Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
    install
    if running; then
        say "already running ($conf)"
        export_line
        return 0
    fi
    # Something half up (a crashed daemon): stop what is left, then start afresh.
    [[ -d "$dir" ]] && stop_daemons
    rm -rf "$dir"
    mkdir -p "$dir"/{munge,state/ctld,state/slurmd,run,log}
    chmod 700 "$dir" "$dir/munge"
    # A key of our own, never the system's /etc/munge/munge.key.
    if command -v mungekey > /dev/null; then
        mungekey --create --keyfile="$dir/munge/munge.key" 2> /dev/null || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    else
        dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    fi
    chmod 400 "$dir/munge/munge.key"
    write_conf
    export SLURM_CONF="$conf"
    munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" --pid-file="$dir/run/munged.pid" \
        --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" --force \
        || die "munged did not start: $(tail -n 3 "$dir/log/munged.log" 2> /dev/null | tr '\n' ' ')"
    slurmctld -f "$conf" -c || die "slurmctld did not start: $(tail -n 3 "$dir/log/slurmctld.log" 2> /dev/null | tr '\n' ' ')"
    slurmd -f "$conf" -N "$node" || die "slurmd did not start: $(tail -n 3 "$dir/log/slurmd.log" 2> /dev/null | tr '\n' ' ')"
    local t0=$SECONDS state=""
    while (( SECONDS - t0 < wait_s )); do
        state="$(sinfo -h -N -n "$node" -o '%t' 2> /dev/null | head -n 1 || true)"
        if [[ "$state" == idle ]]; then
            say "up: node $node idle, $(nproc) CPUs, slurm.conf $conf (took $((SECONDS - t0)) s)"
            export_line
            return 0
        fi
        running || break
        sleep 1
    done
    say "the node did not become idle within $wait_s s (state '${state:-none}'); logs:"
    tail -n 20 "$dir"/log/*.log >&2 2> /dev/null || true
    stop_daemons
    die "the cluster did not come up"
}

stop_pidfile() { # stop_pidfile NAME: TERM the process of run/NAME.pid, KILL it after 10 s
    local f="$dir/run/$1.pid" pid
    [[ -s "$f" ]] || return 0
    pid="$(cat "$f")"
    if kill -0 "$pid" 2> /dev/null; then
        kill -TERM "$pid" 2> /dev/null || true
        for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
        if kill -0 "$pid" 2> /dev/null; then
            say "$1 ($pid) ignored TERM for 10 s; killing it"
            kill -KILL "$pid" 2> /dev/null || true
        fi
    fi
    rm -f "$f"
}

stop_daemons() {
    if [[ -f "$conf" ]] && alive "$dir/run/slurmctld.pid"; then
        export SLURM_CONF="$conf"
        scancel --full --quiet -u "$(id -un)" 2> /dev/null || true
        # Bounded wait for the jobs' processes to end before their slurmd goes.
        for _ in $(seq 30); do
            [[ -z "$(squeue -h -o %i 2> /dev/null || true)" ]] && break
            sleep 1
        done
    fi
    stop_pidfile slurmd
    stop_pidfile slurmctld
    stop_pidfile munged
}

stop() {
    if [[ ! -d "$dir" ]]; then
        say "not running (no $dir)"
        return 0
    fi
    stop_daemons
    rm -rf "$dir"
    say "stopped; removed $dir"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status)
        if running; then say "running ($conf)"; else say "not running"; exit 1; fi ;;
    env) export_line ;;
    *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
