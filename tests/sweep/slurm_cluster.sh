# slurm_cluster.sh - throw-away single-node Slurm cluster (munged + slurmctld
# + slurmd) living entirely inside one directory, for CI tests.
#
#   source slurm_cluster.sh
#   trap slurm_stop EXIT
#   slurm_start "$(mktemp -d)" || exit 1     # exports SLURM_CONF
#   sbatch ...; squeue ...; scontrol ...
#
# Tested with Debian 12 slurm-wlm 22.05.8 / munge 0.5.15, running as root in a
# container (no systemd, no cgroups).  Set -u safe; does not change the
# caller's shell options.  Nothing outside the given directory is written: the
# system /etc/slurm, /etc/munge, /run/munge, /var/spool are never used because
# every path is given explicitly and SLURM_CONF points at our own slurm.conf.

SLURM_FIXTURE_DIR=""      # the TMPDIR given to slurm_start
SLURM_FIXTURE_PIDS=""     # "munged slurmctld slurmd" pids, in start order

# Print a TCP port that nobody listens on (random, so parallel CI jobs on one
# host do not collide; re-checked with ss because random != free).
_slurm_free_port() {
    local p i
    for i in $(seq 1 100); do
        p=$((10000 + RANDOM % 22000))    # below the ephemeral range (32768+)
        [ "$p" = "${1:-}" ] && continue          # must differ from the other one
        if command -v ss >/dev/null; then
            [ -z "$(ss -Hltn "sport = :$p")" ] || continue
        else   # no iproute2: "connection refused" means nobody listens
            (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null && continue
        fi
        echo "$p"; return 0
    done
    return 1
}

_slurm_tails() {   # daemon logs for the error message
    local f
    for f in "$SLURM_FIXTURE_DIR"/log/*; do
        [ -f "$f" ] && { echo "---- $f (tail)"; tail -n 15 "$f"; }
    done >&2
}

slurm_start() {
    local d=${1:?usage: slurm_start TMPDIR}
    [ -z "${SLURM_FIXTURE_DIR:-}" ] || { echo "slurm_start: already running in $SLURM_FIXTURE_DIR" >&2; return 1; }
    d=$(cd "$d" && pwd) || return 1              # absolute: slurm.conf needs it
    SLURM_FIXTURE_DIR=$d
    SLURM_FIXTURE_PIDS=""
    mkdir -p "$d"/{munge,state,spool,log,run,tmp} || return 1
    # munged refuses a group/world-writable socket dir, and warns unless it is
    # world-executable (so non-root clients could reach the socket).
    chmod 755 "$d/munge"

    # --- munge: own key, socket, pid, seed, log -------------------------------
    local sock=$d/munge/munge.socket
    mungekey --create --keyfile="$d/munge/munge.key" 2>/dev/null ||
        { dd if=/dev/urandom of="$d/munge/munge.key" bs=1k count=1 status=none &&
          chmod 400 "$d/munge/munge.key"; } || return 1
    # -F: stay in foreground so $! is the real daemon pid (its log then goes
    # to stderr = log/munged.out; --log-file only keeps it off the system
    # path).  --force: munged otherwise refuses some root/ownership setups.
    munged -F --force --socket="$sock" --key-file="$d/munge/munge.key" \
        --pid-file="$d/run/munged.pid" --seed-file="$d/munge/munged.seed" \
        --log-file="$d/log/munged.log" >"$d/log/munged.out" 2>&1 &
    SLURM_FIXTURE_PIDS=$!
    local i
    for i in $(seq 1 50); do [ -S "$sock" ] && break; sleep 0.1; done
    [ -S "$sock" ] || { echo "slurm_start: munged did not come up" >&2; _slurm_tails; return 1; }

    # --- slurm.conf ----------------------------------------------------------
    local ctld_port slurmd_port node
    ctld_port=$(_slurm_free_port) && slurmd_port=$(_slurm_free_port "$ctld_port") ||
        { echo "slurm_start: no free port" >&2; return 1; }
    # Node line from the hardware, renamed: the machine's hostname may not
    # resolve, "localhost" always does (slurmd is started with -N localhost).
    # (sed, not head: head could SIGPIPE slurmd and trip a caller's pipefail)
    node=$(slurmd -C | sed -n '1s/^NodeName=[^ ]*/NodeName=localhost/p')
    : >"$d/plugstack.conf"      # else /etc/slurm/plugstack.conf is read
    cat >"$d/slurm.conf" <<EOF
ClusterName=upaneltest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
# both daemons and client commands talk to *our* munged; cred_expire also
# is the delay before a requeued job may start again (default 120 s)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock,cred_expire=10
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$d/plugstack.conf
TmpFS=$d/tmp
MailProg=/bin/true
# containers: no cgroups
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# several 1-CPU tasks per node at once
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# requeued jobs (and jobs whose BeginTime passed) are started only by the
# main scheduling loop, which by default runs every 60 s
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_interval=2
# keep finished jobs visible to scontrol for an hour; kill fast on timeout
MinJobAge=3600
KillWait=5
OverTimeLimit=0
InactiveLimit=0
ReturnToService=2
MpiDefault=none
$node State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF=$d/slurm.conf

    # --- daemons (-D: foreground, so $! is the daemon) ------------------------
    slurmctld -D -f "$SLURM_CONF" >"$d/log/slurmctld.out" 2>&1 &
    SLURM_FIXTURE_PIDS="$SLURM_FIXTURE_PIDS $!"
    slurmd -D -N localhost -f "$SLURM_CONF" >"$d/log/slurmd.out" 2>&1 &
    SLURM_FIXTURE_PIDS="$SLURM_FIXTURE_PIDS $!"

    # --- wait until the node is schedulable -----------------------------------
    local state="" limit=${SLURM_FIXTURE_TIMEOUT:-60}
    for i in $(seq 1 $((limit * 2))); do
        state=$(sinfo -h -n localhost -o %T 2>/dev/null) || state=""
        [ "$state" = idle ] && return 0
        sleep 0.5
    done
    echo "slurm_start: node not idle after $limit s (state='$state')" >&2
    _slurm_tails
    return 1
}

slurm_stop() {
    local d=${SLURM_FIXTURE_DIR:-} pids=${SLURM_FIXTURE_PIDS:-} p i e left
    [ -n "$d" ] || return 0                      # never started / already stopped
    # Cancel jobs first, while slurmd still runs: slurmstepd and the job
    # processes are re-parented to init and their command lines do not
    # mention $d, so killing slurmd alone would leak them.
    if [ -n "${SLURM_CONF:-}" ] && [ -f "$SLURM_CONF" ]; then
        if [ -n "$(timeout 10 squeue -h -o %A 2>/dev/null)" ]; then
            timeout 10 scancel --quiet --user="$(id -un)" 2>/dev/null || true
            for i in $(seq 1 30); do
                [ -n "$(timeout 5 squeue -h -o %A 2>/dev/null)" ] || break
                sleep 0.5
            done
        fi
    fi
    # slurmd, slurmctld, then munged (they need munge to shut down cleanly).
    for p in $(echo "$pids" | tr ' ' '\n' | tac); do
        kill -TERM "$p" 2>/dev/null || continue
        for i in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
        kill -KILL "$p" 2>/dev/null || true
        wait "$p" 2>/dev/null || true            # reap (our children)
    done
    # Anything left that is ours: daemons and batch scripts have one of our
    # files on their command line (matched precisely, so that even a TMPDIR of
    # /tmp could not hit strangers); slurmstepd and every job process
    # (re-parented to init) carry SLURM_CONF=$d/slurm.conf in their
    # environment.  The caller ($$, $BASHPID) is never touched; zombies are
    # skipped (container init may be slow to reap them).
    local re
    re=$(printf '%s' "$d" | sed 's/[][\.*^$+?(){}|]/\\&/g')
    left=$(pgrep -f -- "$re/(slurm\.conf|munge/munge\.|spool/)" 2>/dev/null |
           grep -vxF -e "$$" -e "$BASHPID" || true)
    for e in /proc/[0-9]*/environ; do
        p=${e#/proc/}; p=${p%/environ}
        grep -qzxF "SLURM_CONF=$d/slurm.conf" "$e" 2>/dev/null || continue
        grep -qz '^SLURM_JOB_ID=' "$e" 2>/dev/null ||
            [ "$(cat "/proc/$p/comm" 2>/dev/null)" = slurmstepd ] || continue
        case $(ps -o stat= -p "$p" 2>/dev/null) in Z*|"") continue ;; esac
        left="$left $p"
    done
    if [ -n "${left// /}" ]; then
        echo "slurm_stop: killing leftover processes:" >&2
        ps -o pid,args -p "$(echo $left | tr ' ' ,)" >&2 || true
        kill -KILL $left 2>/dev/null || true
    fi
    SLURM_FIXTURE_DIR=""; SLURM_FIXTURE_PIDS=""
    return 0
}
