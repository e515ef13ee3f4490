"""Runs a command and passes only if it exits with exactly the expected
status and its stderr matches a regular expression.

    expect_exit.py STATUS REGEX COMMAND [ARGS...]

Fails (exit 1) for any other status, for death by a signal, for a failure
to start, or when the message does not match; meson's should_fail would
pass all of those.
"""
import re
import subprocess
import sys


def main(argv):
    if len(argv) < 4:
        print('usage: expect_exit.py STATUS REGEX COMMAND [ARGS...]', file=sys.stderr)
        return 1
    want, pattern, cmd = int(argv[1]), argv[2], argv[3:]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        print('FAIL: %s did not run: %s' % (cmd[0], e))
        return 1
    if proc.returncode < 0:
        print('FAIL: killed by signal %d (wanted exit status %d)' % (-proc.returncode, want))
        return 1
    if proc.returncode != want:
        print('FAIL: exit status %d (wanted %d); stderr:\n%s' % (proc.returncode, want, proc.stderr))
        return 1
    if not re.search(pattern, proc.stderr):
        print('FAIL: stderr does not match %r:\n%s' % (pattern, proc.stderr))
        return 1
    print('ok: exit status %d, stderr matches %r' % (want, pattern))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
