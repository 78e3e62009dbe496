"""A private single-node SLURM cluster for the tests: Debian's munged, slurmctld, slurmd, as root.

Nothing goes to /etc or /run: the config, the munge key and socket, the daemons' state, logs and
pid files all live in one folder, and the clients find the cluster through ``SLURM_CONF`` (so an
installed site config, if any, is never read or changed). The daemons run in the foreground
(``munged --foreground``, ``slurmctld -D``, ``slurmd -D``) as children started here, each with a
pid file written here; ``stop`` ends exactly those processes (and cancels the cluster's jobs
first), never anything found by name.

Facts this rests on (measured on Debian 12, slurm 22.05, munge 0.5.15, no systemd): the postinst
scripts start no daemon without systemd; munged refuses a socket folder that is not 0755 and a
key that is not 0600; ``SlurmctldHost=<short hostname>(127.0.0.1)`` with ``NodeAddr=127.0.0.1``;
``RealMemory`` above the detected value drains the node; ``proctrack/linuxproc``, ``task/none``
and no accounting need no cgroups or slurmdbd.

    python3 tests/helpers/slurm_cluster.py start DIR     # prints: export SLURM_CONF=DIR/slurm.conf
    python3 tests/helpers/slurm_cluster.py stop DIR
"""
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

#: The Debian packages and the programs of theirs the cluster needs.
DEBS = ("slurmctld", "slurmd", "slurm-client", "munge")
PROGRAMS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "sinfo", "scancel")

#: The daemons in start order (stop goes in reverse).
DAEMONS = ("munged", "slurmctld", "slurmd")

#: Seconds slurm waits between SIGTERM and SIGKILL when it ends a job (a time limit, scancel).
KILL_WAIT = 5


class ClusterError(RuntimeError):
    """The cluster could not be started; the message says which daemon and where its log is."""


def missing_programs():
    """The programs of PROGRAMS not found (on PATH or in /usr/sbin, where Debian puts daemons)."""
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin" + os.pathsep + "/sbin"
    return [p for p in PROGRAMS if shutil.which(p, path=path) is None]


def _exe(name):
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin" + os.pathsep + "/sbin"
    return shutil.which(name, path=path) or name


def _free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _node_facts():
    """(node name, CPUs, RealMemory in MB) as ``slurmd -C`` detects them."""
    out = subprocess.run([_exe("slurmd"), "-C"], capture_output=True, text=True, timeout=30).stdout
    fields = dict(kv.split("=", 1) for kv in out.split() if "=" in kv)
    return fields.get("NodeName", socket.gethostname().split(".")[0]), int(fields.get("CPUs", 1)), \
        int(fields.get("RealMemory", 1024))


class Cluster:
    """One private cluster in ``folder``: ``start()``, ``env`` (SLURM_CONF), ``stop()``."""

    def __init__(self, folder, cpus=None):
        self.folder = os.path.abspath(folder)
        self.conf = os.path.join(self.folder, "slurm.conf")
        self.cpus = cpus
        self.env = dict(os.environ, SLURM_CONF=self.conf)

    def path(self, *parts):
        return os.path.join(self.folder, *parts)

    def pid_file(self, daemon):
        return self.path("pids", f"{daemon}.pid")

    def _write_config(self):
        for sub in ("munge", "state", "spool", "pids", "log"):
            os.makedirs(self.path(sub), exist_ok=True)
        for folder in (self.folder, self.path("munge")):
            os.chmod(folder, 0o755)             # munged refuses a socket folder that is not 0755
        key = self.path("munge", "munge.key")
        if not os.path.exists(key):
            with open(os.open(key, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600), "wb") as fh:
                fh.write(os.urandom(1024))
        os.chmod(key, 0o600)
        node, cpus, memory = _node_facts()
        host = socket.gethostname().split(".")[0]
        lines = [
            "# a private single-node cluster (tests/helpers/slurm_cluster.py)",
            "ClusterName=scoria",
            f"SlurmctldHost={host}(127.0.0.1)",
            f"SlurmctldPort={_free_port()}",
            f"SlurmdPort={_free_port()}",
            "AuthType=auth/munge",
            "CredType=cred/munge",
            f"AuthInfo=socket={self.path('munge', 'munge.socket')}",
            "SlurmUser=root",
            "SlurmdUser=root",
            f"StateSaveLocation={self.path('state')}",
            f"SlurmdSpoolDir={self.path('spool')}",
            f"SlurmctldPidFile={self.path('state', 'slurmctld.pid')}",
            f"SlurmdPidFile={self.path('spool', 'slurmd.pid')}",
            f"SlurmctldLogFile={self.path('log', 'slurmctld.log')}",
            f"SlurmdLogFile={self.path('log', 'slurmd.log')}",
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_CPU",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            "JobCompType=jobcomp/none",
            "MpiDefault=none",
            "ReturnToService=2",
            f"KillWait={KILL_WAIT}",
            "MinJobAge=600",
            "SchedulerParameters=sched_interval=2",
            f"NodeName={node} NodeAddr=127.0.0.1 CPUs={self.cpus or cpus} "
            f"RealMemory={max(256, memory * 3 // 4)} State=UNKNOWN",
            f"PartitionName=ci Nodes={node} Default=YES MaxTime=INFINITE State=UP",
        ]
        with open(self.conf, "w") as fh:
            fh.write("\n".join(lines) + "\n")
        self.node = node

    def _spawn(self, daemon, cmd):
        log = open(self.path("log", f"{daemon}.out"), "ab")
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                env=self.env, start_new_session=True)
        log.close()
        with open(self.pid_file(daemon), "w") as fh:
            fh.write(f"{proc.pid}\n")
        return proc

    def _wait(self, what, test, proc, daemon, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if proc.poll() is not None:
                raise ClusterError(f"{daemon} exited with {proc.returncode} "
                                   f"(see {self.path('log')}/{daemon}*)")
            if test():
                return
            time.sleep(0.2)
        raise ClusterError(f"{what} not ready within {timeout} s (see {self.path('log')}/)")

    def _client(self, *cmd, timeout=30):
        return subprocess.run([_exe(cmd[0]), *cmd[1:]], capture_output=True, text=True,
                              env=self.env, timeout=timeout)

    def start(self, timeout=30):
        """Write the config and start the three daemons; return self once the node is idle."""
        self._write_config()
        sock = self.path("munge", "munge.socket")
        munged = self._spawn("munged", [
            _exe("munged"), "--foreground", "--force", f"--socket={sock}",
            f"--key-file={self.path('munge', 'munge.key')}",
            f"--pid-file={self.path('munge', 'munged.pid')}",
            f"--log-file={self.path('log', 'munged.log')}",
            f"--seed-file={self.path('munge', 'munged.seed')}"])
        self._wait("munged", lambda: os.path.exists(sock), munged, "munged", timeout)
        ctld = self._spawn("slurmctld", [_exe("slurmctld"), "-D", "-i", "-f", self.conf])
        self._wait("slurmctld", lambda: "UP" in self._client("scontrol", "ping").stdout,
                   ctld, "slurmctld", timeout)
        slurmd = self._spawn("slurmd", [_exe("slurmd"), "-D", "-N", self.node, "-f", self.conf])
        self._wait("the node", lambda: self._client("sinfo", "-h", "-N", "-o", "%T").stdout.strip()
                   in ("idle", "mixed", "allocated"), slurmd, "slurmd", timeout)
        return self

    def stop(self, timeout=20):
        """Cancel the cluster's jobs, then end the daemons named by this cluster's pid files."""
        if os.path.exists(self.conf) and os.path.exists(self.pid_file("slurmctld")):
            try:
                self._client("scancel", "--full", "--user", "root", timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                pass
        for daemon in reversed(DAEMONS):
            try:
                with open(self.pid_file(daemon)) as fh:
                    pid = int(fh.read().strip())
            except (OSError, ValueError):
                continue
            _end(pid, timeout)
            os.remove(self.pid_file(daemon))


def _end(pid, timeout):
    """SIGTERM the process ``pid``, SIGKILL it after ``timeout`` s; reap it if it is our child."""
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if os.waitpid(pid, os.WNOHANG)[0] == pid:
                return
        except ChildProcessError:           # not our child (the CLI's stop): poll for it
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                return
        time.sleep(0.1)
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def main(argv):
    if len(argv) != 2 or argv[0] not in ("start", "stop"):
        print(__doc__.strip().splitlines()[-2].strip() + "\n" + __doc__.strip().splitlines()[-1].strip())
        return 2
    cluster = Cluster(argv[1])
    if argv[0] == "stop":
        cluster.stop()
        return 0
    try:
        cluster.start()
    except ClusterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        cluster.stop()
        return 1
    print(f"export SLURM_CONF={cluster.conf}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
