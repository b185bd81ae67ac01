# Debian's PostgreSQL server, and throwaway clusters of it for the tests and benchmarks that
# run the server on PostgreSQL (issue 8). Sourced, not run:
#
#   source scripts/lib/postgres.sh
#   start_postgres_cluster     # installs the server if missing (ensure_postgres), starts a
#                              # cluster of its own on 127.0.0.1 and a free port, exports
#                              # SWARM_TEST_POSTGRES_URL=postgres://swarm@127.0.0.1:PORT/postgres
#   ...                        # the cluster is stopped and its directory removed when the
#                              # script exits (or earlier: stop_postgres_cluster)
#
# Also set: POSTGRES_BINDIR (the server's programs: psql, pg_dump, pgbench …),
# SWARM_POSTGRES_DIR (the cluster's directory: data/, server.log, the socket) and
# SWARM_POSTGRES_PORT. The role `swarm` is the cluster's superuser, with no password, from
# 127.0.0.1 and the socket only: the test harness creates a database per test server with it.
#
# Never Debian's own cluster (`main`, port 5432, which the package creates): a cluster of
# our own starts from nothing, so every run sees the same settings, and it runs beside any
# other PostgreSQL on the machine without touching it.

# `say` and `apt_install`, and set -euo pipefail as in every script of ours.
if ! declare -F say >/dev/null || ! declare -F apt_install >/dev/null; then
  # shellcheck source=scripts/lib/toolchain.sh
  source "$(dirname "${BASH_SOURCE[0]}")/toolchain.sh"
fi

# Makes sure PostgreSQL's server programs are here (installing Debian's `postgresql` when
# they are not) and sets POSTGRES_BINDIR to them: /usr/lib/postgresql/<version>/bin, the
# newest version installed, whichever Debian release this is. SWARM_POSTGRES_BINDIR picks
# another installation (a directory holding postgres, initdb and pg_ctl).
ensure_postgres() {
  if [ -n "${POSTGRES_BINDIR:-}" ] && _pg_is_bindir "$POSTGRES_BINDIR"; then
    return 0
  fi
  if [ -n "${SWARM_POSTGRES_BINDIR:-}" ]; then
    _pg_is_bindir "$SWARM_POSTGRES_BINDIR" ||
      { _pg_fail "SWARM_POSTGRES_BINDIR=$SWARM_POSTGRES_BINDIR holds no postgres, initdb and pg_ctl"; return 1; }
    POSTGRES_BINDIR="$SWARM_POSTGRES_BINDIR"
    return 0
  fi
  if ! POSTGRES_BINDIR="$(_pg_find_bindir)"; then
    say "Installing PostgreSQL from Debian (for the tests on PostgreSQL; once)"
    _pg_install_without_starting || return 1
    POSTGRES_BINDIR="$(_pg_find_bindir)" ||
      { _pg_fail "installed Debian's postgresql, but found no server programs in /usr/lib/postgresql/*/bin"; return 1; }
  fi
}

# Starts a throwaway cluster in DIR (created; it must not exist or be empty), by default a
# new temporary directory, on 127.0.0.1 and a free port, and exports SWARM_TEST_POSTGRES_URL.
# Idempotent: while this shell's cluster runs, a second call changes nothing. It is stopped
# and DIR removed when the shell that started it exits: an EXIT trap, run after the EXIT trap
# the script had already set (so the script's servers stop before their database does), and
# a watchdog for when the trap cannot run (the script killed with SIGKILL, or an EXIT trap
# set later that replaced ours). Call it in the script's own shell, not in $( ), or the
# exported URL stays in the subshell and the cluster stops with it.
start_postgres_cluster() {
  if _pg_running_here; then
    return 0
  fi
  ensure_postgres || return 1
  local dir="${1:-}" port="" started=0 _
  if [ -n "$dir" ]; then
    if [ -e "$dir" ] && [ -n "$(ls -A "$dir" 2>/dev/null)" ]; then
      _pg_fail "$dir is not empty (the cluster's directory is removed when it stops, so it must be new)"
      return 1
    fi
    mkdir -p "$dir" || { _pg_fail "cannot create $dir"; return 1; }
  else
    dir="$(mktemp -d "${TMPDIR:-/tmp}/swarm-postgres.XXXXXX")" || { _pg_fail "cannot create a temporary directory"; return 1; }
  fi
  dir="$(cd "$dir" && pwd -P)"
  # The socket's path (DIR/.s.PGSQL.PORT) must fit a sockaddr_un, 107 bytes.
  if [ "${#dir}" -gt 90 ]; then
    _pg_fail "$dir is too long a path for the cluster's Unix socket (at most 90 characters)"
    rm -rf "$dir"
    return 1
  fi
  SWARM_POSTGRES_DIR="$dir"
  _pg_prepare_dir "$dir" || { _pg_discard "$dir"; return 1; }

  # --no-sync: initdb does not flush the new cluster's files to disk (0.1 s of its 0.5 s
  # here, more on slower disks). Only a power cut in the next seconds could lose them, and
  # with them a throwaway cluster; a crash of the server cannot (they are in the OS's
  # cache), and the running server fsyncs as always (below).
  # --locale=C: byte order, the same on every machine, and no locale lookups.
  if ! _pg_as_owner "$dir" "$POSTGRES_BINDIR/initdb" --pgdata="$dir/data" --username=swarm \
    --auth=trust --encoding=UTF8 --locale=C --no-sync >"$dir/initdb.log" 2>&1; then
    _pg_fail "initdb failed:"
    tail -n 20 "$dir/initdb.log" >&2
    _pg_discard "$dir"
    return 1
  fi
  _pg_write_config "$dir" || { _pg_discard "$dir"; return 1; }

  # A port that is free now can be taken before the server binds it: then another.
  for _ in 1 2 3 4 5; do
    port="$(_pg_free_port)" || { _pg_fail "found no free port on 127.0.0.1"; break; }
    _pg_set_port "$dir" "$port" || break
    rm -f "$dir/server.log"
    if _pg_ctl "$dir" start -w -t 60 -s -l "$dir/server.log" >>"$dir/pg_ctl.log" 2>&1; then
      started=1
      break
    fi
    if ! grep -q -e 'could not bind' -e 'Address already in use' "$dir/server.log" 2>/dev/null; then
      break
    fi
    _pg_ctl "$dir" stop -m immediate -w -t 10 -s >/dev/null 2>&1 || true
  done
  if [ "$started" != 1 ]; then
    _pg_fail "the PostgreSQL server did not start${port:+ on port $port}; its log:"
    tail -n 20 "$dir/server.log" "$dir/pg_ctl.log" >&2 2>/dev/null || true
    _pg_discard "$dir"
    return 1
  fi

  SWARM_POSTGRES_PORT="$port"
  _SWARM_PG_LAST_PORT="$port"
  _SWARM_PG_OWNER="$BASHPID"
  _SWARM_PG_PID="$(head -n 1 "$dir/data/postmaster.pid")"
  export SWARM_TEST_POSTGRES_URL="postgres://swarm@127.0.0.1:$port/postgres"
  if ! "$POSTGRES_BINDIR/psql" "$SWARM_TEST_POSTGRES_URL" -X -q -t -A -c 'SELECT 1' >/dev/null 2>"$dir/psql.log"; then
    _pg_fail "the server started but does not answer at $SWARM_TEST_POSTGRES_URL:"
    cat "$dir/psql.log" >&2
    stop_postgres_cluster
    return 1
  fi
  _pg_start_watchdog "$dir"
  _pg_register_exit_trap
}

# Stops this shell's cluster and removes its directory; nothing when none runs. Immediate
# shutdown: no checkpoint to write for data about to be deleted. The server's process is
# also ended by its PID, in case its data directory went first (a script's trap that removed
# a directory holding it), which pg_ctl needs.
stop_postgres_cluster() {
  local dir="${SWARM_POSTGRES_DIR:-}"
  if [ -z "$dir" ]; then
    return 0
  fi
  if [ -f "$dir/data/postmaster.pid" ]; then
    _pg_ctl "$dir" stop -m immediate -w -t 30 -s >/dev/null 2>&1 || true
  fi
  _pg_end_process "${_SWARM_PG_PID:-}"
  rm -rf "$dir"
  # shellcheck disable=SC2034 # SWARM_POSTGRES_PORT is for the scripts that source this
  SWARM_POSTGRES_DIR="" SWARM_POSTGRES_PORT="" _SWARM_PG_OWNER="" _SWARM_PG_PID=""
  unset SWARM_TEST_POSTGRES_URL
}

# Stops this shell's cluster and starts it again on the same port with its data, for
# durability tests: MODE immediate (the default) is a crash as far as the database can tell
# (no shutdown checkpoint; it replays its WAL at start), fast a clean shutdown.
restart_postgres_cluster() {
  local mode="${1:-immediate}" dir="${SWARM_POSTGRES_DIR:-}"
  if ! _pg_running_here; then
    _pg_fail "restart_postgres_cluster: no cluster of this shell is running"
    return 1
  fi
  _pg_ctl "$dir" stop -m "$mode" -w -t 60 -s >>"$dir/pg_ctl.log" 2>&1 ||
    { _pg_fail "the cluster did not stop ($mode)"; return 1; }
  if ! _pg_ctl "$dir" start -w -t 60 -s -l "$dir/server.log" >>"$dir/pg_ctl.log" 2>&1; then
    _pg_fail "the cluster did not start again; its log:"
    tail -n 20 "$dir/server.log" >&2
    return 1
  fi
  _SWARM_PG_PID="$(head -n 1 "$dir/data/postmaster.pid")"
}

# --- the parts ---

_pg_fail() { echo "postgres.sh: $*" >&2; return 1; }

_pg_is_bindir() { [ -x "$1/postgres" ] && [ -x "$1/initdb" ] && [ -x "$1/pg_ctl" ] && [ -x "$1/psql" ]; }

_pg_find_bindir() {
  local dir
  while IFS= read -r dir; do
    if _pg_is_bindir "$dir"; then
      echo "$dir"
      return 0
    fi
  done <<<"$(printf '%s\n' /usr/lib/postgresql/*/bin | sort -V -r)"
  return 1
}

# Debian's postgresql creates a cluster `main` on port 5432 and, where services may start,
# starts it. We want only the programs, so the install runs with a policy-rc.d that refuses
# service starts (Debian's own mechanism, honoured by invoke-rc.d and deb-systemd-invoke),
# unless the machine has one already (as containers do). The `main` cluster stays, stopped.
# Without the recommended packages (sysstat and its timers): the server is all we need.
# apt's and the package scripts' output goes to a log, shown only if the install fails.
_pg_install_without_starting() {
  local policy=/usr/sbin/policy-rc.d ours=0 status=0 log
  log="$(mktemp "${TMPDIR:-/tmp}/swarm-postgres-install.XXXXXX.log")"
  if [ "$(id -u)" -eq 0 ] && [ ! -e "$policy" ]; then
    printf '#!/bin/sh\n# Written by scripts/lib/postgres.sh during an install, then removed.\nexit 101\n' >"$policy" &&
      chmod 755 "$policy" && ours=1
  fi
  (apt_install --no-install-recommends postgresql) >"$log" 2>&1 || status=$?
  if [ "$ours" = 1 ]; then
    rm -f "$policy"
  fi
  if [ "$status" -ne 0 ]; then
    _pg_fail "could not install Debian's postgresql (apt-get install postgresql exited with $status):"
    tail -n 30 "$log" >&2
    rm -f "$log"
    return 1
  fi
  rm -f "$log"
}

# The cluster's processes run as `postgres` when we are root (initdb and the server refuse
# root), as ourselves otherwise; their working directory is the cluster's, which they can
# read (not the caller's, /root say).
_pg_as_owner() {
  local dir="$1"
  shift
  if [ "$(id -u)" -eq 0 ]; then
    (cd "$dir" && runuser -u postgres -- "$@")
  else
    (cd "$dir" && "$@")
  fi
}

_pg_ctl() {
  local dir="$1"
  shift
  _pg_as_owner "$dir" "$POSTGRES_BINDIR/pg_ctl" --pgdata="$dir/data" "$@"
}

_pg_prepare_dir() {
  local dir="$1"
  chmod 700 "$dir" || { _pg_fail "cannot chmod $dir"; return 1; }
  if [ "$(id -u)" -eq 0 ]; then
    if ! id -u postgres >/dev/null 2>&1; then
      _pg_fail "there is no postgres user (Debian's postgresql package creates it); PostgreSQL refuses to run as root"
      return 1
    fi
    chown postgres:postgres "$dir" || { _pg_fail "cannot give $dir to the postgres user"; return 1; }
    if ! runuser -u postgres -- test -w "$dir"; then
      _pg_fail "the postgres user cannot reach $dir: a directory above it is closed to others (mktemp -d makes them 0700); leave DIR out for a temporary directory of its own"
      return 1
    fi
  fi
}

# Settings of our own, in swarm.conf next to postgresql.conf (included at its end, so they
# win over its defaults).
_pg_write_config() {
  local dir="$1" data="$1/data"
  # Trust, without passwords, from the socket and 127.0.0.1 only; nothing else may connect.
  cat >"$data/pg_hba.conf" <<'EOF' || { _pg_fail "cannot write pg_hba.conf"; return 1; }
# A throwaway test cluster (scripts/lib/postgres.sh): the socket and 127.0.0.1, no password.
local all         all                trust
host  all         all  127.0.0.1/32  trust
local replication all                trust
host  replication all  127.0.0.1/32  trust
EOF
  cat >"$data/swarm.conf" <<EOF || { _pg_fail "cannot write swarm.conf"; return 1; }
# A throwaway test cluster (scripts/lib/postgres.sh).
listen_addresses = '127.0.0.1'
port = 5432
unix_socket_directories = '$dir'
# ~20 test servers at once with pools of 8, plus psql and the harness's own connections.
max_connections = 300
# Durable, as in production: the tests check that acknowledged trials survive crashes.
fsync = on
synchronous_commit = on
full_page_writes = on
# Fast, and harmless in a throwaway cluster:
# - no JIT: compiling a query with LLVM takes longer than the short queries of the tests
#   and the benchmarks' small ones take to run, and makes timings jump.
jit = off
# - checkpoints rarer under the benchmarks' load (each is a burst of writes that shows in
#   the latencies); a crash then replays more WAL at start, seconds at most here.
max_wal_size = 2GB
timezone = 'UTC'
log_timezone = 'UTC'
log_line_prefix = '%m [%p] %q%u@%d '
EOF
  printf "\n# Added by scripts/lib/postgres.sh\ninclude 'swarm.conf'\n" >>"$data/postgresql.conf" ||
    { _pg_fail "cannot write postgresql.conf"; return 1; }
  if [ "$(id -u)" -eq 0 ]; then
    chown postgres:postgres "$data/pg_hba.conf" "$data/swarm.conf"
  fi
}

_pg_set_port() {
  sed -i "s/^port = [0-9]*$/port = $2/" "$1/data/swarm.conf" || { _pg_fail "cannot set the port in swarm.conf"; return 1; }
}

# A port nobody listens on (on any address), below Linux's ephemeral range (32768 and up)
# so no outgoing connection holds it, and not the one this shell's last cluster had.
_pg_free_port() {
  local port _
  for _ in $(seq 200); do
    port=$((20000 + RANDOM % 12000))
    if [ "$port" = "${_SWARM_PG_LAST_PORT:-}" ]; then
      continue
    fi
    if ! _pg_port_in_use "$port"; then
      echo "$port"
      return 0
    fi
  done
  return 1
}

_pg_port_in_use() {
  if command -v ss >/dev/null 2>&1; then
    [ -n "$(ss -Hltn "sport = :$1" 2>/dev/null)" ]
  else
    (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
  fi
}

_pg_running_here() {
  [ -n "${SWARM_POSTGRES_DIR:-}" ] && [ "${_SWARM_PG_OWNER:-}" = "$BASHPID" ] &&
    [ -f "$SWARM_POSTGRES_DIR/data/postmaster.pid" ] &&
    _pg_is_live_postgres "$(head -n 1 "$SWARM_POSTGRES_DIR/data/postmaster.pid")"
}

# A setup that failed half way: stop whatever started, remove the directory.
_pg_discard() {
  _pg_ctl "$1" stop -m immediate -w -t 10 -s >/dev/null 2>&1 || true
  rm -rf "$1"
  SWARM_POSTGRES_DIR=""
}

# The EXIT trap, once per shell: the script's own EXIT trap first (it stops the servers that
# use the database), then ours; with errexit off, so that a failing step of theirs does not
# leave the cluster running. Theirs sees the script's exit status in `$?` (stages.sh prints
# it), so it is restored after `set +e`, which would otherwise leave 0 there.
_pg_register_exit_trap() {
  if [ "${_SWARM_PG_TRAP_SHELL:-}" = "$BASHPID" ]; then
    return 0
  fi
  local previous words
  # `trap -p EXIT` prints `trap -- 'COMMAND' EXIT`, quoted for the shell to read back.
  previous="$(trap -p EXIT)"
  if [ -n "$previous" ]; then
    eval "words=($previous)"
    previous="${words[2]}"
  fi
  # shellcheck disable=SC2064 # the script's trap is expanded now, on purpose
  trap "_swarm_pg_exit_status=\$?
set +e
(exit \$_swarm_pg_exit_status)
${previous}
stop_postgres_cluster" EXIT
  _SWARM_PG_TRAP_SHELL="$BASHPID"
}

# Ends a server process by its PID if it still runs and is PostgreSQL's (the PID may have
# been reused): SIGQUIT, the immediate shutdown, then SIGKILL after 10 s.
_pg_end_process() {
  local pid="$1" _
  _pg_is_live_postgres "$pid" || return 0
  kill -QUIT "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    _pg_is_live_postgres "$pid" || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
}

# PID is a PostgreSQL process that has not exited. An exited one stays a zombie until its
# parent, init here (pg_ctl detaches the server), reaps it: up to a second or so on some
# machines, and `kill -0` succeeds on a zombie.
_pg_is_live_postgres() {
  local stat
  [ -n "$1" ] && [ "$(cat "/proc/$1/comm" 2>/dev/null)" = postgres ] || return 1
  stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
  stat="${stat##*) }"
  [ "${stat%% *}" != Z ]
}

# A process in a session of its own (out of reach of signals sent to the script's process
# group) that stops the cluster and removes its directory once the shell that started it is
# gone, for when that shell could not run its EXIT trap. It ignores the signals a script's
# end brings (Ctrl-C, a SIGTERM to the group) and ends by itself within a second of
# stop_postgres_cluster removing the directory.
_pg_start_watchdog() {
  local dir="$1" owner="$BASHPID" run_as=()
  if [ "$(id -u)" -eq 0 ]; then
    run_as=(runuser -u postgres --)
  fi
  # shellcheck disable=SC2016 # the script is bash -c's, with its own $1 …
  setsid bash -c '
    owner="$1" dir="$2" pid="$3" pg_ctl="$4"
    shift 4
    trap "" HUP INT TERM QUIT
    while kill -0 "$owner" 2>/dev/null && [ -d "$dir" ]; do sleep 1; done
    if [ -f "$dir/data/postmaster.pid" ]; then
      (cd "$dir" && "$@" "$pg_ctl" --pgdata="$dir/data" stop -m immediate -w -t 30 -s)
    fi
    is_postgres() {
      [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = postgres ] || return 1
      stat="$(cat "/proc/$pid/stat" 2>/dev/null)" || return 1
      stat="${stat##*) }"
      [ "${stat%% *}" != Z ]
    }
    if is_postgres; then
      kill -QUIT "$pid"
      for _ in $(seq 100); do is_postgres || break; sleep 0.1; done
      if is_postgres; then kill -KILL "$pid"; fi
    fi
    rm -rf "$dir"
  ' swarm-postgres-watchdog "$owner" "$dir" "$_SWARM_PG_PID" "$POSTGRES_BINDIR/pg_ctl" "${run_as[@]}" \
    </dev/null >/dev/null 2>&1 &
  # Not a job of the script's: a bare `wait` there must not wait for it.
  disown "$!" 2>/dev/null || true
}
