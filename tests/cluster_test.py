#!/usr/bin/env python3
"""Sharded runs, `swarmform merge` and MPI runs (docs/cluster.md).

  cluster_test.py BIN CASE [MPIRUN]

CASE: shard-grid, shard-sim, shard-unique (K = 1, 2, 3, 7 shards merged = one run),
merge-refusals (exit 2 and the reason), mpi-same (mpirun -np 2 and -np 3 = one process),
mpi-kill (a rank killed mid-run, then --resume: no trial lost or doubled),
optimise-shard (optimise --objective grid in K = 1, 2, 3 shards of a step directory = one
process; refusals), optimise-mpi (mpirun -np 2 and -np 3 = one process; a killed MPI search
with a step directory run again = one process),
unique-kill (a unique search killed mid-run, by rank or whole, MPI and sharded, then --resume:
no subtree lost or doubled).
The MPI cases exit 77 (skipped, with the reason) only when MPIRUN is empty: a build without MPI.
"""
import csv
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

BIN = sys.argv[1]
CASE = sys.argv[2]
MPIRUN = sys.argv[3] if len(sys.argv) > 3 else ""
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TMP = tempfile.mkdtemp(prefix=f"swarmform-cluster-{CASE}-")
MPI_FLAGS = ["--oversubscribe", "--allow-run-as-root", "--mca", "btl", "self,vader"]

# Fields of a manifest that say where, when and how a run ran, not what it computed.
HOST_FIELDS = {"host", "start_time", "end_time", "threads", "command_line", "ranks", "merged_from", "resumed_at"}

COMMANDS = {
    "grid": ["grid", "triangle4", "--trials", "23", "--seed", "5", "--quiet"],
    "sim": ["sim", "triangle4", "--trials", "9", "--seed", "3", "--time-limit", "60", "--quiet"],
    "unique": ["unique", "triangle16", "--variant", "alt3", "--format", "json", "--max-listed", "50", "--quiet"],
}


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def run(args, expect=None, mpi=0):
    cmd = ([MPIRUN, "-np", str(mpi)] + MPI_FLAGS if mpi else []) + [BIN] + args
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if expect is not None and p.returncode not in (expect if isinstance(expect, tuple) else (expect,)):
        fail(f"{' '.join(cmd)}: exit {p.returncode}, expected {expect}\n{p.stdout[-2000:]}\n{p.stderr[-3000:]}")
    return p


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def trials_without_wall(path):
    rows = list(csv.reader(io.StringIO(read(path))))
    wall = rows[0].index("wall_s")
    return [r[:wall] + r[wall + 1:] for r in rows]


def unique_json_without_times(path):
    j = json.loads(read(path))
    j["search"].pop("seconds", None)
    j["search"].pop("threads", None)
    return j


def text_without_times(text):
    return "\n".join(line for line in text.splitlines() if "seconds" not in line and "thread" not in line)


def manifest_without_host(path):
    m = json.loads(read(path))
    return {k: v for k, v in m.items() if k not in HOST_FIELDS}


def same_run(command, a, b, what):
    """Run directories a and b hold the same results (timings and host fields aside)."""
    if manifest_without_host(f"{a}/manifest.json") != manifest_without_host(f"{b}/manifest.json"):
        fail(f"{what}: manifests differ\n{manifest_without_host(a + '/manifest.json')}\n"
             f"{manifest_without_host(b + '/manifest.json')}")
    if command == "unique":
        if unique_json_without_times(f"{a}/unique.json") != unique_json_without_times(f"{b}/unique.json"):
            fail(f"{what}: unique.json differs")
        if text_without_times(read(f"{a}/unique.txt")) != text_without_times(read(f"{b}/unique.txt")):
            fail(f"{what}: unique.txt differs")
        return
    if trials_without_wall(f"{a}/trials.csv") != trials_without_wall(f"{b}/trials.csv"):
        fail(f"{what}: trials.csv differs")
    for f in ["summary.json", "steps.svg" if command == "grid" else "times.svg"]:
        if read(f"{a}/{f}") != read(f"{b}/{f}"):
            fail(f"{what}: {f} differs")


def reference(command):
    ref = f"{TMP}/ref-{command}"
    run(COMMANDS[command] + ["--out", ref], expect=(0, 1))
    return ref


def shard_case(command):
    ref = reference(command)
    if command == "unique":
        # The run directory's report is the plain search's (stdout JSON), timings aside. A run
        # directory always searches (in subtrees); without one, --method search does.
        plain = run(COMMANDS[command] + ["--method", "search"], expect=(0, 1)).stdout
        j = json.loads(plain)
        j["search"].pop("seconds")
        j["search"].pop("threads")
        if j != unique_json_without_times(f"{ref}/unique.json"):
            fail("unique --out: unique.json differs from the plain search's JSON")
        if json.loads(read(f"{ref}/manifest.json"))["tasks"] < 7:
            fail("unique: too few subtrees for 7 shards")
    for k in [1, 2, 3, 7]:
        dirs = []
        for i in range(1, k + 1):
            d = f"{TMP}/{command}-{i}of{k}"
            run(COMMANDS[command] + ["--shard", f"{i}/{k}", "--out", d], expect=(0, 1))
            m = json.loads(read(f"{d}/manifest.json"))
            if m["shard"]["index"] != i or m["shard"]["count"] != k:
                fail(f"{d}: manifest not marked as shard {i}/{k}")
            dirs.append(d)
        merged = f"{TMP}/{command}-merged{k}"
        # The shards in any order.
        p = run(["merge"] + dirs[::-1] + ["--out", merged, "--quiet"], expect=(0, 1))
        same_run(command, ref, merged, f"{command}: {k} shards merged")
        print(f"{command}: {k} shard(s) merged = one run")


def refusals():
    base = COMMANDS["grid"]
    dirs = {}
    for i in (1, 2, 3):
        dirs[i] = f"{TMP}/r{i}"
        run(base + ["--shard", f"{i}/3", "--out", dirs[i]], expect=(0, 1))
    other = f"{TMP}/other2"
    run(["grid", "triangle4", "--trials", "23", "--seed", "6", "--quiet", "--shard", "2/3", "--out", other],
        expect=(0, 1))
    whole = f"{TMP}/whole"
    run(base + ["--out", whole], expect=(0, 1))
    unfinished = f"{TMP}/unfinished3"
    shutil.copytree(dirs[3], unfinished)
    m = json.loads(read(f"{unfinished}/manifest.json"))
    m["end_time"] = None
    with open(f"{unfinished}/manifest.json", "w") as f:
        json.dump(m, f)
    short = f"{TMP}/short3"
    shutil.copytree(dirs[3], short)
    lines = read(f"{short}/trials.csv").splitlines(True)
    with open(f"{short}/trials.csv", "w") as f:
        f.writelines(lines[:-1])
    cases = [
        ([dirs[1], other, dirs[3]], ["different runs", other, "master_seed"]),
        ([dirs[1], dirs[3]], ["shard 2/3", "missing"]),
        ([dirs[1], dirs[2], dirs[2], dirs[3]], ["shard 2/3", "given twice"]),
        ([dirs[1], dirs[2], unfinished], ["shard 3/3", unfinished, "unfinished"]),
        ([dirs[1], dirs[2], short], ["shard 3/3", short, "unfinished"]),
        ([dirs[1], dirs[2], whole], [whole, "not a shard"]),
        ([dirs[1], f"{TMP}/nothing"], ["no manifest.json"]),
    ]
    for n, (given, words) in enumerate(cases):
        out = f"{TMP}/refused{n}"
        p = run(["merge"] + given + ["--out", out], expect=2)
        for w in words:
            if w not in p.stderr:
                fail(f"merge {given}: the message does not say '{w}': {p.stderr}")
        if os.path.exists(f"{out}/manifest.json"):
            fail(f"merge {given}: refused but wrote {out}")
        print(f"refused with exit 2: {p.stderr.strip()}")
    # An unfinished shard resumed is that shard: the merge is then the whole run.
    run(["grid", "--resume", short, "--quiet"], expect=(0, 1))
    run(["grid", "--resume", unfinished, "--quiet"], expect=(0, 1))
    for n, last in enumerate([short, unfinished]):
        resumed = f"{TMP}/resumed{n}"
        run(["merge", dirs[1], dirs[2], last, "--out", resumed, "--quiet"], expect=(0, 1))
        same_run("grid", whole, resumed, f"merge after --resume {last}")
    ok = f"{TMP}/ok"
    run(["merge", dirs[1], dirs[2], dirs[3], "--out", ok, "--quiet"], expect=(0, 1))
    p = run(["merge", dirs[1], dirs[2], dirs[3], "--out", ok], expect=2)
    if "already holds" not in p.stderr:
        fail(f"merge into a run directory: {p.stderr}")


def need_mpi():
    if not MPIRUN:
        print("SKIPPED: swarmform was built without MPI (install libopenmpi-dev openmpi-bin: scripts/install-deps.sh)")
        sys.exit(77)


def mpi_same():
    need_mpi()
    for command in ["grid", "sim", "unique"]:
        ref = reference(command)
        for np_ in (2, 3):
            d = f"{TMP}/{command}-np{np_}"
            run(COMMANDS[command] + ["--out", d], expect=(0, 1), mpi=np_)
            if json.loads(read(f"{d}/manifest.json")).get("ranks") != np_:
                fail(f"{d}: the manifest does not say {np_} ranks (not an MPI run?)")
            same_run(command, ref, d, f"{command}: mpirun -np {np_}")
            print(f"{command}: mpirun -np {np_} = one process")
    # A shard spread over ranks is still that shard.
    d = f"{TMP}/grid-shard-np2"
    run(COMMANDS["grid"] + ["--shard", "2/3", "--out", d], expect=(0, 1), mpi=2)
    one = f"{TMP}/grid-shard-one"
    run(COMMANDS["grid"] + ["--shard", "2/3", "--out", one], expect=(0, 1))
    same_run("grid", one, d, "grid --shard 2/3: mpirun -np 2")
    # An error is the user's on every rank: exit 2, every rank ends.
    p = run(COMMANDS["grid"] + ["--out", d], mpi=2)
    if p.returncode != 2 or "already holds a batch" not in p.stderr:
        fail(f"mpirun into a used run directory: exit {p.returncode}, {p.stderr[-500:]}")


def rank_pids(rank, marker):
    """Processes of an MPI job whose command line has `marker`, with their rank."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cmdline = read(f"/proc/{pid}/cmdline").split("\0")
            env = open(f"/proc/{pid}/environ", "rb").read().split(b"\0")
        except OSError:
            continue
        if BIN not in cmdline[0] or marker not in cmdline:
            continue
        if f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
            pids.append(int(pid))
    return pids


def mpi_kill():
    need_mpi()
    # 2,000 trials (about 2.5 s on 2 threads): a batch of a fifth of that took half a second,
    # so a poll starved by the tests running beside it could miss the whole run.
    count = 2000
    args = ["grid", "triangle9", "--trials", str(count), "--seed", "11", "--quiet"]
    ref = f"{TMP}/kill-ref"
    run(args + ["--out", ref, "--threads", "2"], expect=(0, 1))
    d = f"{TMP}/kill-run"
    cmd = [MPIRUN, "-np", "3"] + MPI_FLAGS + [BIN] + args + ["--out", d]
    job = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    killed = False
    deadline = time.time() + 120
    while time.time() < deadline and job.poll() is None:
        try:
            rows = read(f"{d}/trials.csv").count("\n") - 1
        except OSError:
            rows = 0
        if rows >= 40:
            for pid in rank_pids(1, d):
                os.kill(pid, signal.SIGKILL)
                killed = True
            if killed:
                break
        time.sleep(0.05)
    job.wait(timeout=120)
    if not killed:
        fail("rank 1 was not found or the job ended before it was killed (make the batch longer)")
    rows = read(f"{d}/trials.csv").count("\n") - 1
    if rows >= count:
        fail("the job finished although a rank was killed")
    print(f"rank 1 killed; the run directory holds {rows} of {count} trials; mpirun exit {job.returncode}")
    run(["grid", "--resume", d, "--quiet"], expect=(0, 1), mpi=2)
    trials = trials_without_wall(f"{d}/trials.csv")
    indices = [int(r[0]) for r in trials[1:]]
    if indices != list(range(count)):
        fail(f"after --resume: trials lost or doubled ({len(indices)} rows, {len(set(indices))} distinct)")
    if trials != trials_without_wall(f"{ref}/trials.csv"):
        fail("after --resume: trials.csv differs from one process's")
    if read(f"{d}/summary.json") != read(f"{ref}/summary.json"):
        fail("after --resume: summary.json differs")
    print(f"resumed: {count} trials, none lost or doubled, = one process")

OPTIMISE = ["optimise", "triangle4", "--objective", "grid", "--trials", "12", "--population", "6",
            "--generations", "4", "--no-exact", "--format", "json", "--quiet"]
OPT_SEED = ["--seed", "3"]


def optimise_report(text, what):
    """The JSON report of optimise without its timings."""
    try:
        j = json.loads(text)
    except json.JSONDecodeError:
        fail(f"{what}: no JSON report on stdout: {text[:300]}")
    for it in j["iterations"]:
        it.pop("seconds", None)
    return j


def optimise_reference():
    ref_policy = f"{TMP}/opt-ref.json"
    p = run(OPTIMISE + OPT_SEED + ["--out", ref_policy], expect=0)
    ref = optimise_report(p.stdout, "one process")
    if ref["objective_after"] >= ref["objective_before"]:
        fail("optimise: the small case does not improve on its start (make it a case that does)")
    return ref, read(ref_policy)


def optimise_same(p, policy, ref, what):
    if optimise_report(p.stdout, what) != ref[0]:
        fail(f"{what}: the report differs from one process's")
    if read(policy) != ref[1]:
        fail(f"{what}: the policy file differs from one process's")


def optimise_shards():
    ref = optimise_reference()
    generations = 4
    for k in [1, 2, 3]:
        d = f"{TMP}/opt-steps{k}"
        policy = f"{TMP}/opt-{k}.json"
        reports = 0
        # The dependency-chain recipe (docs/cluster.md): one step of every shard per
        # generation; after generations + 1 steps every generation is complete.
        for step in range(generations + 1):
            for i in range(1, k + 1):
                p = run(OPTIMISE + OPT_SEED + ["--shard", f"{i}/{k}", "--run-dir", d, "--out", policy], expect=0)
                if p.stdout:
                    optimise_same(p, policy, ref, f"optimise: shard {i}/{k} at step {step}")
                    reports += 1
        if reports == 0:
            fail(f"optimise: {k} shards: no shard reported after {generations + 1} steps")
        # The finisher: no --shard, every generation complete.
        os.remove(policy)
        p = run(OPTIMISE + OPT_SEED + ["--run-dir", d, "--out", policy], expect=0)
        optimise_same(p, policy, ref, f"optimise: {k} shards, finished without --shard")
        shares = sorted(os.listdir(f"{d}/gen-000000"))
        if shares != [f"shard-{i}.txt" for i in range(1, k + 1)]:
            fail(f"optimise: {k} shards: generation 0 holds {shares}")
        print(f"optimise: {k} shard(s) stepped = one process")
    # The loop recipe: all shards at once, each waiting for the others.
    d = f"{TMP}/opt-wait"
    procs = [subprocess.Popen([BIN] + OPTIMISE + OPT_SEED + ["--shard", f"{i}/3", "--run-dir", d, "--wait", "120",
                                                             "--out", f"{TMP}/opt-wait{i}.json"],
                              cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for i in (1, 2, 3)]
    for i, proc in zip((1, 2, 3), procs):
        out, err = proc.communicate(timeout=300)
        if proc.returncode != 0:
            fail(f"optimise --wait shard {i}/3: exit {proc.returncode}: {err[-1000:]}")
        optimise_same(subprocess.CompletedProcess([], 0, out, err), f"{TMP}/opt-wait{i}.json", ref,
                      f"optimise: shard {i}/3 with --wait")
    print("optimise: 3 shards at once with --wait = one process")
    # Refusals, exit 2 with the reason.
    d = f"{TMP}/opt-refuse"
    run(OPTIMISE + OPT_SEED + ["--shard", "1/3", "--run-dir", d], expect=0)
    cases = [
        (OPTIMISE + ["--seed", "4", "--shard", "2/3", "--run-dir", d], ["another configuration", "seed"]),
        (OPTIMISE + OPT_SEED + ["--max-steps", "5000", "--shard", "2/3", "--run-dir", d], ["another configuration", "max_steps"]),
        (OPTIMISE + OPT_SEED + ["--shard", "2/4", "--run-dir", d], ["3 shard", "2/4", "mixed"]),
        (OPTIMISE + OPT_SEED + ["--run-dir", d], ["generation 0", "shards 2/3, 3/3", "missing"]),
        (OPTIMISE + OPT_SEED + ["--shard", "2/3"], ["--run-dir"]),
    ]
    doubled = (OPTIMISE + OPT_SEED + ["--shard", "3/3", "--run-dir", d], ["shard-2.txt", "shard 1/3 is doubled"])
    for n, (args, words) in enumerate(cases + [doubled]):
        if n == len(cases):  # a copied share: shard 1/3 twice, 2/3 missing
            shutil.copy(f"{d}/gen-000000/shard-1.txt", f"{d}/gen-000000/shard-2.txt")
        p = run(args, expect=2)
        for w in words:
            if w not in p.stderr:
                fail(f"{' '.join(args)}: the message does not say '{w}': {p.stderr}")
        print(f"refused with exit 2: {p.stderr.strip()}")
    if os.path.exists(f"{d}/gen-000000/shard-3.txt"):
        fail("optimise: a refused shard wrote its share")


def optimise_mpi():
    need_mpi()
    ref = optimise_reference()
    for np_ in (2, 3):
        policy = f"{TMP}/opt-np{np_}.json"
        p = run(OPTIMISE + OPT_SEED + ["--out", policy], expect=0, mpi=np_)
        optimise_same(p, policy, ref, f"optimise: mpirun -np {np_}")
        print(f"optimise: mpirun -np {np_} = one process")
    # Shards whose steps run under mpirun: still one process's result.
    d = f"{TMP}/opt-mpi-steps"
    policy = f"{TMP}/opt-mpi-steps.json"
    last = None
    for step in range(5):
        for i in (1, 2):
            p = run(OPTIMISE + OPT_SEED + ["--shard", f"{i}/2", "--run-dir", d, "--out", policy], expect=0,
                    mpi=2 if i == 1 else 0)
            last = p if p.stdout else last
    if last is None:
        fail("optimise: shards under mpirun: no report")
    optimise_same(last, policy, ref, "optimise: 2 shards, shard 1 under mpirun -np 2")
    print("optimise: 2 shards, one of them under mpirun -np 2 = one process")
    # A killed MPI search with a step directory (one shard) resumes from its last complete
    # generation: the rerun's result is one process's.
    longer = ["optimise", "triangle9", "--objective", "grid", "--trials", "40", "--population", "6",
              "--generations", "8", "--no-exact", "--format", "json", "--quiet", "--seed", "2"]
    policy = f"{TMP}/opt-long.json"
    ref_long = (optimise_report(run(longer + ["--out", policy], expect=0).stdout, "one process"), read(policy))
    d = f"{TMP}/opt-kill"
    job = subprocess.Popen([MPIRUN, "-np", "2"] + MPI_FLAGS + [BIN] + longer + ["--run-dir", d],
                           cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.time() + 120
    killed = False
    while time.time() < deadline and job.poll() is None:
        if os.path.exists(f"{d}/gen-000002/shard-1.txt"):
            killed = kill_whole_job(job, d)
            break
        time.sleep(0.02)
    job.wait(timeout=60)
    if not killed or os.path.exists(f"{d}/gen-000008/shard-1.txt"):
        fail("optimise: the MPI search was not killed mid-run (make it longer)")
    done = sorted(x for x in os.listdir(d) if x.startswith("gen-"))
    print(f"optimise: mpirun -np 2 killed after generations {done[0]}..{done[-1]}")
    p = run(longer + ["--run-dir", d, "--out", policy], expect=0, mpi=2)
    optimise_same(p, policy, ref_long, "optimise: killed under mpirun, run again")
    print("optimise: killed under mpirun, run again with --run-dir = one process")
    p = run(["optimise", "triangle4", "--max-iterations", "2", "--quiet"], mpi=2)
    if p.returncode != 2 or "only --objective grid" not in p.stderr:
        fail(f"optimise --objective exact under mpirun: exit {p.returncode}, {p.stderr[-500:]}")


UNIQUE_LONG = ["unique", "--all-static", "-n", "11", "--format", "json", "--max-listed", "5", "--quiet"]


def subtree_lines(d):
    """task -> line of a unique run directory's subtrees.jsonl; fails on a doubled subtree."""
    lines = {}
    for line in read(f"{d}/subtrees.jsonl").splitlines():
        t = json.loads(line)["task"]
        if t in lines:
            fail(f"{d}: subtree {t} is in subtrees.jsonl twice")
        lines[t] = line
    return lines


def kill_whole_job(job, marker):
    """As when the job's node dies: mpirun (its process group) and every rank at once.
    True when ranks (processes of BIN with `marker` on their command line) were found."""
    pids = marked_pids(marker)
    os.killpg(job.pid, signal.SIGKILL)
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return bool(pids)


def marked_pids(marker):
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            cmdline = read(f"/proc/{pid}/cmdline").split("\0")
        except OSError:
            continue
        if BIN in cmdline[0] and marker in cmdline:
            pids.append(int(pid))
    return pids


def kill_when(job, d, at_least, kill, what):
    """Runs `kill` once the run directory d holds at least `at_least` subtrees; waits for the end."""
    killed = False
    deadline = time.time() + 120
    while time.time() < deadline and job.poll() is None:
        try:
            done = read(f"{d}/subtrees.jsonl").count("\n")
        except OSError:
            done = 0
        if done >= at_least:
            killed = kill()
            if killed:
                break
        time.sleep(0.02)
    job.wait(timeout=120)
    if not killed:
        fail(f"{what}: not killed before the search ended (make the search longer)")
    deadline = time.time() + 30
    while marked_pids(d) and time.time() < deadline:
        time.sleep(0.1)
    if marked_pids(d):
        fail(f"{what}: processes of the killed run are still running: {marked_pids(d)}")


def unique_kill():
    refs = {}

    def reference_of(search):
        key = tuple(search)
        if key not in refs:
            ref = f"{TMP}/uk-ref{len(refs)}"
            run(search + ["--out", ref, "--threads", "2"], expect=(0, 1))
            refs[key] = (ref, json.loads(read(f"{ref}/manifest.json"))["tasks"], subtree_lines(ref))
        return refs[key]

    def check(search, d, what, expect_tasks=None):
        ref, tasks, ref_lines = reference_of(search)
        lines = subtree_lines(d)
        wanted = expect_tasks if expect_tasks is not None else set(range(tasks))
        if set(lines) != wanted:
            fail(f"{what}: subtrees lost ({len(wanted - set(lines))}) or foreign ({len(set(lines) - wanted)})")
        for t, line in lines.items():
            if line != ref_lines[t]:
                fail(f"{what}: subtree {t} differs from the uninterrupted run's")

    cases = []
    if MPIRUN:
        def rank1(job, d):
            def kill():
                pids = rank_pids(1, d)
                for pid in pids:
                    os.kill(pid, signal.SIGKILL)
                return bool(pids)
            return kill

        def whole(job, d):
            return lambda: kill_whole_job(job, d)
        # A search of several seconds (-n 11): the other ranks go on for about a second after
        # one is killed, until mpirun ends the job, and the 1-second -n 10 search once ended
        # in CI before the kill of the whole job landed (the poll starved by the tests beside it).
        cases += [("rank 1 of 3 killed", rank1, 3, UNIQUE_LONG), ("the whole mpirun killed", whole, 2, UNIQUE_LONG)]
    else:
        print("(MPI cases skipped: swarmform was built without MPI)")
    for n, (what, make_kill, np_, search) in enumerate(cases):
        _, tasks, _ = reference_of(search)
        d = f"{TMP}/uk-mpi{n}"
        cmd = [MPIRUN, "-np", str(np_)] + MPI_FLAGS + [BIN] + search + ["--out", d]
        job = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
        kill_when(job, d, 50, make_kill(job, d), f"unique: {what}")
        have = read(f"{d}/subtrees.jsonl").count("\n")
        if have >= tasks:
            fail(f"unique: {what}: the search finished although it was killed")
        print(f"unique: {what}; the run directory holds {have} of {tasks} subtrees")
        run(["unique", "--resume", d, "-q"], expect=(0, 1), mpi=2)
        check(search, d, f"unique: {what}, resumed on 2 ranks")
        same_run("unique", reference_of(search)[0], d, f"unique: {what}, resumed")
        print(f"unique: {what}, resumed: {tasks} subtrees once each, counts and counter-examples = one run")
    ref, tasks, _ = reference_of(UNIQUE_LONG)
    # Without MPI: one shard of three killed (SIGKILL) mid-run, refused by merge, resumed, merged.
    # (A third of -n 10 takes half a second, which a starved poll can miss: -n 11 here too.)
    shards = [f"{TMP}/uk-shard{i}" for i in (1, 2, 3)]
    for i in (1, 3):
        run(UNIQUE_LONG + ["--shard", f"{i}/3", "--out", shards[i - 1]], expect=(0, 1))
    d = shards[1]
    job = subprocess.Popen([BIN] + UNIQUE_LONG + ["--shard", "2/3", "--out", d, "--threads", "2"], cwd=ROOT,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kill_when(job, d, 100, lambda: (job.send_signal(signal.SIGKILL), True)[1], "unique --shard 2/3")
    have = read(f"{d}/subtrees.jsonl").count("\n")
    print(f"unique --shard 2/3 killed; its run directory holds {have} subtrees")
    p = run(["merge"] + shards + ["--out", f"{TMP}/uk-refused"], expect=2)
    if "shard 2/3" not in p.stderr or "unfinished" not in p.stderr:
        fail(f"merge with the killed shard: {p.stderr}")
    run(["unique", "--resume", d, "-q"], expect=(0, 1))
    check(UNIQUE_LONG, d, "unique --shard 2/3 killed, resumed", {t for t in range(tasks) if t % 3 == 1})
    merged = f"{TMP}/uk-merged"
    run(["merge"] + shards + ["--out", merged, "--quiet"], expect=(0, 1))
    check(UNIQUE_LONG, merged, "unique: 3 shards, one killed and resumed, merged")
    same_run("unique", ref, merged, "unique: 3 shards, one killed and resumed, merged")
    print("unique: a killed shard resumed, merged = one uninterrupted run")


try:
    if CASE.startswith("shard-"):
        shard_case(CASE[len("shard-"):])
    elif CASE == "merge-refusals":
        refusals()
    elif CASE == "mpi-same":
        mpi_same()
    elif CASE == "mpi-kill":
        mpi_kill()
    elif CASE == "unique-kill":
        unique_kill()
    elif CASE == "optimise-shard":
        optimise_shards()
    elif CASE == "optimise-mpi":
        optimise_mpi()
    else:
        fail(f"unknown case {CASE}")
finally:
    shutil.rmtree(TMP, ignore_errors=True)
print("OK")
