"""The cluster path for real: the repo's SLURM profile on a one-node SLURM cluster
(scripts/slurm_start.sh, started by scripts/test.sh; the fixture starts it if it is not up).

1. A tiny DEM scene declaring 2 MPI ranks goes through the whole chain as SLURM jobs (deck,
   LAMMPS on 2 ranks started by srun in a 2-task job, binning, matched model, comparison), and
   its results equal those of the same scene run locally (mpirun, the same 2 ranks and seed).
2. A DEM job with a 1-minute wall-time limit and a longer run is killed by SLURM, retried by
   Snakemake and resumed from its newest restart until the run is complete.
"""

import gzip
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
PROFILE = ROOT / "workflow" / "profiles" / "slurm"
TINY = ROOT / "tests" / "data" / "scenes" / "tiny-dem.yaml"
#: the test cluster's partition (scripts/slurm_start.sh); it has no accounting, so any account
PARTITION = "segbench"
ACCOUNT = "segbench-ci"
CASE = "tiny-dem.small"

pytestmark = [pytest.mark.slurm, pytest.mark.lammps, pytest.mark.slow]


@pytest.fixture(scope="module")
def slurm_cluster():
    """The one-node cluster: started here only if it is not up (the script is idempotent)."""
    subprocess.run(["bash", str(ROOT / "scripts" / "slurm_start.sh")], check=True, capture_output=True)
    yield


def write_scene(directory: Path, **small) -> Path:
    """The repo's tiny DEM scene with its small variant changed by ``small``."""
    directory.mkdir(parents=True)
    scene = yaml.safe_load(TINY.read_text())
    scene["dem"]["small"].update(small)
    path = directory / "tiny-dem.yaml"
    path.write_text(yaml.safe_dump(scene, sort_keys=False))
    return path


def snakemake(workdir: Path, scenes: Path, *args, slurm: bool):
    """Snakemake on the workflow from ``workdir``; with ``slurm``, through the repo's profile."""
    # no accuracy study, no calibration (config/calibration is not found from workdir: refused)
    (workdir / "no_accuracy.yaml").write_text("accuracy: {enabled: false}\ncalibration: {enabled: false}\n")
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
           "--configfile", str(ROOT / "config/config.yaml"), "no_accuracy.yaml", "--config", f"scenes_dir={scenes}"]
    env = dict(os.environ)
    if slurm:
        # the account and partition a user exports (the profile reads them); this cluster has no
        # accounting database, so the job states come from squeue, polled every few seconds
        env.update(SEGBENCH_SLURM_ACCOUNT=ACCOUNT, SEGBENCH_SLURM_PARTITION=PARTITION)
        cmd += ["--workflow-profile", str(PROFILE), "--slurm-status-command", "squeue",
                "--slurm-init-seconds-before-status-checks", "2", "--latency-wait", "5"]
    else:
        cmd += ["--cores", "2"]
    proc = subprocess.run(cmd + list(args), cwd=workdir, capture_output=True, text=True, env=env)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"{' '.join(cmd + list(args))} failed:\n{text[-5000:]}"
    return text


def submitted_jobs(text: str) -> dict[str, list[int]]:
    """SLURM job ids per rule, from Snakemake's output (a rule's block up to the next one)."""
    jobs: dict[str, list[int]] = {}
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", text):
        m = re.match(r"(local)?rule (\w+):", block)
        if m:
            ids = [int(i) for i in re.findall(r"submitted with SLURM jobid (\d+)", block)]
            jobs.setdefault(m.group(2), []).extend(ids)
    return jobs


def scontrol_job(job_id: int) -> str:
    return subprocess.run(["scontrol", "show", "job", str(job_id)], capture_output=True, text=True, check=True).stdout


def mpi_grid(log_text: str) -> list[int]:
    """Ranks of every LAMMPS start in a log: the product of its processor grid."""
    return [int(a) * int(b) * int(c) for a, b, c in re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", log_text)]


def frames(run_dir: Path) -> dict[int, str]:
    """Dump frames of a run directory by timestep (the file name's), text decompressed."""
    out = {}
    for path in (run_dir / "dump").iterdir():
        step = int(path.name.split(".")[1])
        out[step] = (gzip.open(path, "rt") if path.suffix == ".gz" else path.open()).read()
    return out


def test_tiny_scene_through_slurm_equals_local_run(tmp_path, slurm_cluster):
    scenes = write_scene(tmp_path / "scenes", mpi_ranks=2, t_end=2.0, seeds=[1]).parent
    target = f"results/{CASE}/compare/summary.csv"
    on_slurm, local = tmp_path / "slurm", tmp_path / "local"
    on_slurm.mkdir(), local.mkdir()
    text = snakemake(on_slurm, scenes, target, slurm=True)

    jobs = submitted_jobs(text)
    for rule in ("dem_deck", "dem_run", "dem_bin", "model_matched", "compare"):
        assert len(jobs.get(rule, [])) == 1, (rule, jobs)
    # the DEM job: 2 tasks of one CPU each, LAMMPS started by srun inside it on 2 ranks
    dem_job = scontrol_job(jobs["dem_run"][0])
    assert "NumTasks=2 " in dem_job and "NumCPUs=2 " in dem_job and f"Partition={PARTITION} " in dem_job, dem_job
    assert f"Account={ACCOUNT} " in dem_job
    run_dir = on_slurm / f"results/{CASE}/dem/seed1"
    complete = json.loads((run_dir / "complete.json").read_text())
    (attempt,) = complete["attempts"]
    assert attempt["slurm_job_id"] == str(jobs["dem_run"][0])
    assert attempt["mpi"] == "srun" and attempt["finished"] and complete["ranks"] == 2
    log = (run_dir / "log.lammps").read_text()
    assert mpi_grid(log) == [2] and "on 2 procs" in log
    # every rule that costs time left its Snakemake benchmark
    for name in ("dem_run_seed1", "dem_bin", "compare"):
        bench = pd.read_csv(on_slurm / f"results/benchmarks/{CASE}/{name}.tsv", sep="\t")
        assert len(bench) == 1 and bench["s"].iloc[0] > 0

    snakemake(local, scenes, target, slurm=False)
    local_log = (local / f"results/{CASE}/dem/seed1/log.lammps").read_text()
    assert mpi_grid(local_log) == [2]
    # the same seed on the same 2-rank grid: the same trajectory, bit for bit
    slurm_frames, local_frames = frames(run_dir), frames(local / f"results/{CASE}/dem/seed1")
    assert sorted(slurm_frames) == sorted(local_frames) and len(slurm_frames) == 5     # t = 0, 0.5, ..., 2
    assert slurm_frames == local_frames
    for table in ("dem/timeseries.csv", "dem/profiles.csv", "model/timeseries.csv", "model/profiles.csv",
                  "compare/summary.csv", "compare/profile_errors.csv"):
        pd.testing.assert_frame_equal(pd.read_csv(on_slurm / f"results/{CASE}" / table),
                                      pd.read_csv(local / f"results/{CASE}" / table), check_exact=True, obj=table)


def test_dem_job_killed_at_its_time_limit_resumes_from_newest_restart(tmp_path, slurm_cluster):
    # one rank, long enough to outlast a 1-minute limit at least twice: t = 150 (1.6e6 steps of
    # 166 spheres) took just under a minute on an idle core after the faster settling of
    # 2026-12-15 (LAMMPS finished, the job was killed writing its record); t = 300 then took
    # about 2 min, but on 2026-12-18 (LAMMPS's chute benchmark at 90 ns per atom-step against
    # 199 that day) t = 600 ran to its end in 75 s inside the first attempt: SLURM checks the
    # limits every 30 s, so an attempt may run 90 s. t = 1500: about 3 min on that machine,
    # three or more attempts; up to 13 on one 2.5x slower; restarts every 5 time units
    # (settling, which is not resumable, takes about 15 s)
    scenes = write_scene(tmp_path / "scenes", mpi_ranks=1, t_end=1500.0, seeds=[1]).parent
    scene_file = scenes / "tiny-dem.yaml"
    scene = yaml.safe_load(scene_file.read_text())
    scene["dem"]["sampling"].update(dump_interval=10.0, restart_interval=5.0, thermo_interval=5.0)
    scene_file.write_text(yaml.safe_dump(scene, sort_keys=False))
    work = tmp_path / "work"
    work.mkdir()
    target = f"results/{CASE}/dem/seed1/complete.json"
    text = snakemake(work, scenes, target, "--set-resources", "dem_run:runtime=1", "--retries", "12", slurm=True)

    attempts_ids = submitted_jobs(text)["dem_run"]
    assert len(attempts_ids) >= 2, text[-3000:]
    # every attempt but the last reached its time limit; SLURM ended it, Snakemake retried it
    for job_id in attempts_ids[:-1]:
        assert "JobState=TIMEOUT" in scontrol_job(job_id) and "TimeLimit=00:01:00" in scontrol_job(job_id)
    assert "JobState=COMPLETED" in scontrol_job(attempts_ids[-1])

    run_dir = work / f"results/{CASE}/dem/seed1"
    meta = json.loads((run_dir / "dem.json").read_text())
    assert meta["complete"] is True and "error" not in meta
    complete = json.loads((run_dir / "complete.json").read_text())
    attempts = complete["attempts"]
    assert [a["slurm_job_id"] for a in attempts] == [str(i) for i in attempts_ids]
    # the first attempt was cut short and the last finished; one in between may have finished
    # LAMMPS just before the limit ended it while it wrote its record (seen under load): the next
    # attempt then finds LAMMPS's end marker and only completes the record (resumes from nothing)
    assert attempts[0]["finished"] is False and attempts[-1]["finished"] is True
    # SLURM's SIGTERM at the limit reached the rule's script, which recorded the attempt's cost
    # (an attempt whose LAMMPS had finished had recorded itself before the signal came: seen
    # 2026-12-15, attempt 2 finished at 60.3 s of its 60-s limit, ended_by None)
    cut_short = [a for a in attempts[:-1] if not a["finished"]]
    assert cut_short and all(a.get("ended_by") == "SIGTERM" and a["wall_time_s"] > 20 for a in cut_short)
    # each retry started from a newer restart than the one before (the first from none)
    restart_steps = [a["newest_restart_step"] for a in attempts]
    assert restart_steps[0] is None and all(b > (a or 0) for a, b in zip(restart_steps, restart_steps[1:]))
    record_only = any(a["finished"] for a in attempts[:-1])       # the last read no restart
    if record_only:
        assert attempts[-1]["resumed_from"] is None and restart_steps[-1] > 0
    else:
        assert attempts[-1]["resumed_from"] == restart_steps[-1] > 0
    assert complete["wall_time_s_all_attempts"] > 60.0

    # frames: one per dump interval from the tilt to the last step, none missing, none twice
    interval = meta["dump"]["interval_steps"]
    steps = sorted(frames(run_dir))
    assert steps == list(range(0, meta["end_step"] + 1, interval))
    for step, text_frame in frames(run_dir).items():
        lines = text_frame.splitlines()
        assert lines[0] == "ITEM: TIMESTEP" and int(lines[1]) == step
        assert text_frame.count("ITEM: TIMESTEP") == 1
        assert int(lines[3]) == meta["n_atoms"]["flowing"] + meta["n_atoms"]["base"]
    # the log was appended to: the first run's start, then one restart read per resumed attempt
    log = (run_dir / "log.lammps").read_text()
    resumed = [int(step) for step in re.findall(r"^read_restart\s+restart/chute\.(\d+)\.restart", log, re.M)]
    assert resumed == (restart_steps[1:-1] if record_only else restart_steps[1:])
    # one processor grid per attempt that ran LAMMPS (a record-only attempt did not)
    assert mpi_grid(log) == [1] * (len(attempts) - int(record_only))
    assert log.count("Loop time of") >= 3      # settling, the tilted run's first part, its last
