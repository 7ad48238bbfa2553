#!/usr/bin/env bash
# Signals (issue 9, item 8): a tool stopped by SIGINT, SIGTERM, SIGHUP (and the
# other catchable fatal signals) while its output is still a temporary file
# removes the temporary and dies by the same signal; so does a pipeline of tools
# interrupted as a terminal's Ctrl-C does. SIGKILL cannot be caught: what it
# leaves is recognisable by name and never taken for an output.
# Python starts the tools: a shell's background jobs ignore SIGINT.
set -euo pipefail
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$bin/octex-sample-asset" -o "$tmp/s.gltf" --size 64 >/dev/null
"$bin/oct-procedural" --depth 9 -o "$tmp/p9.oct" 2>/dev/null
"$bin/oct-pack" "$tmp/p9.oct" -o "$tmp/p9.octr" 2>/dev/null

python3 - "$bin" "$tmp" <<'PY'
import os, re, resource, signal, subprocess, sys, time

bin_dir, tmp = sys.argv[1], sys.argv[2]
work = os.path.join(tmp, "work")
os.mkdir(work)
TEMP = re.compile(r"^\..+\.tmp\.(\d+)\.[A-Za-z0-9]{6}$")
failures = []

def temporaries():
    return [n for n in os.listdir(work) if TEMP.match(n)]

def wait_for_temporary(proc, seconds=60):
    end = time.time() + seconds
    while time.time() < end:
        if temporaries():
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.002)
    return False

def check(name, args, sig, stdin=None, feed=None, group=False, limit=None):
    """Runs args, waits for its temporary, sends sig; the process must die by
    sig and leave no temporary and no output."""
    for n in os.listdir(work):
        os.unlink(os.path.join(work, n))
    pre = (lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))) if limit else None
    proc = subprocess.Popen(args, stdin=stdin, stdout=subprocess.PIPE if group else subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=group, preexec_fn=pre)
    if feed is not None:
        proc.stdin.write(feed)  # part of the input; the pipe stays open
        proc.stdin.flush()
    if limit:
        proc.wait(timeout=120)  # the kernel sends SIGXFSZ itself
    elif not wait_for_temporary(proc):
        failures.append(f"{name}: no temporary file appeared (exit {proc.poll()})")
        proc.kill(); proc.wait()
        return
    else:
        (os.killpg if group else os.kill)(proc.pid, sig)
        proc.wait(timeout=60)
    if proc.stdin:
        proc.stdin.close()
    if proc.returncode != -sig:
        failures.append(f"{name}: exit {proc.returncode}, wanted death by signal {sig}")
    left = os.listdir(work)
    if left:
        failures.append(f"{name}: left {left}")

out = os.path.join(work, "out.oct")
selftest = [f"{bin_dir}/oct-selftest-cli", "--bytes", "100000", "--pause-after", "5000"]
for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGALRM,
            signal.SIGUSR1, signal.SIGUSR2, signal.SIGXCPU, signal.SIGPIPE):
    check(f"selftest {sig.name}", selftest + ["-o", out, "--also", os.path.join(work, "also.bin")], sig)
check("selftest SIGXFSZ (a file size limit)", [f"{bin_dir}/oct-selftest-cli", "--bytes", "100000", "-o", out],
      signal.SIGXFSZ, limit=4096)

check("oct-procedural SIGTERM", [f"{bin_dir}/oct-procedural", "--depth", "10", "-o", out], signal.SIGTERM)
check("uv2oct SIGINT", [f"{bin_dir}/uv2oct", f"{tmp}/s.gltf", "--depth", "10", "-o", out], signal.SIGINT)
check("uv2oct SIGHUP", [f"{bin_dir}/uv2oct", f"{tmp}/s.gltf", "--depth", "10", "-o", out], signal.SIGHUP)
with open(f"{tmp}/p9.oct", "rb") as f:
    head = f.read(4096)
check("oct-pack from a pipe SIGTERM", [f"{bin_dir}/oct-pack", "-", "-o", os.path.join(work, "p.octr")],
      signal.SIGTERM, stdin=subprocess.PIPE, feed=head)
check("oct-pack --unpack SIGINT", [f"{bin_dir}/oct-pack", "--unpack", f"{tmp}/p9.octr", "-o", out], signal.SIGINT)
# A pipeline, as Ctrl-C stops it: SIGINT to the whole process group.
pipeline = ["bash", "-c", f"'{bin_dir}/uv2oct' '{tmp}/s.gltf' --depth 10 -o - | '{bin_dir}/oct-pack' - -o '{work}/pipe.octr'"]
check("uv2oct | oct-pack, SIGINT to the group", pipeline, signal.SIGINT, group=True)

# SIGKILL: the leftover is hidden, names its tool's process, and does not end in the output's extension.
for n in os.listdir(work):
    os.unlink(os.path.join(work, n))
proc = subprocess.Popen(selftest + ["-o", out], stderr=subprocess.DEVNULL)
if wait_for_temporary(proc):
    proc.kill(); proc.wait()
    left = temporaries()
    if len(left) != 1 or TEMP.match(left[0]).group(1) != str(proc.pid) or left[0].endswith(".oct"):
        failures.append(f"SIGKILL: leftover {left} is not .out.oct.tmp.{proc.pid}.XXXXXX")
    if os.path.exists(out):
        failures.append("SIGKILL: the output exists")
else:
    failures.append("SIGKILL: no temporary appeared")
    proc.kill(); proc.wait()

if failures:
    print("\n".join("FAIL: " + f for f in failures), file=sys.stderr)
    sys.exit(1)
PY
echo "signals: ok"
