"""sandsph's exit codes (README.md, `sandsph --help`): 0 success, 2 bad
input, 1 failed run. A crash is none of them: a process killed by signal N
has returncode -N; through mpiexec (Open MPI 4.1.4, measured here) the
launch exits 128+N and prints "exited on signal N". A test that expects a
clean failure must tell it from a crash: expect_exit does."""
import re
import signal

SUCCESS, FAILED_RUN, BAD_INPUT = 0, 1, 2
_MPI_SIGNAL = re.compile(r"exited on signal (\d+)")


def _name(n):
    try:
        return signal.Signals(n).name
    except ValueError:
        return "signal %d" % n


def signal_death(rc, text=""):
    """The signal that killed the launch ('SIGSEGV'), or None."""
    if rc is not None and rc < 0:
        return _name(-rc)
    if rc is not None and 128 < rc < 128 + 65:  # mpiexec: 128+N
        return _name(rc - 128) + " (exit %d through mpiexec)" % rc
    m = _MPI_SIGNAL.search(text or "")  # a rank's death, whatever mpiexec's code
    return _name(int(m.group(1))) + " (a rank, said mpiexec)" if m else None


def expect_exit(rc, code, text=""):
    """(ok, description): rc is exactly `code` and nothing died by a
    signal. text: the launch's output (mpiexec names a rank's signal
    death there even when it exits with another rank's code)."""
    died = signal_death(rc, text)
    if died:
        return False, "killed by %s, expected exit %d" % (died, code)
    return rc == code, "exit %s%s" % (rc, "" if rc == code else ", expected %d" % code)
