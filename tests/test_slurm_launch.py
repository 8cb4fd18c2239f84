"""How LAMMPS's MPI ranks are started: the launcher named by the rule's ``resources.mpi``."""

import os
import stat

import pytest

from lammps_inputs import run


def fake_program(directory, name, target=None):
    """An executable ``name`` in ``directory`` (a symlink to ``target`` if given)."""
    path = directory / name
    if target is None:
        path.write_text("#!/bin/sh\n")
        path.chmod(path.stat().st_mode | stat.S_IXUSR)
    else:
        path.symlink_to(directory / target)
    return path


def test_srun_gets_the_task_count_and_keeps_its_options():
    assert run.mpi_launch_prefix(2, "srun") == ["srun", "-n", "2"]
    assert run.mpi_launch_prefix(64, "srun --mpi=pmix") == ["srun", "--mpi=pmix", "-n", "64"]
    cmd = run.lammps_command("in.resume", 4, "lmp", {"restart": "restart/chute.10.restart"}, mpi="srun")
    assert cmd == ["srun", "-n", "4", "lmp", "-in", "in.resume", "-log", "none", "-nocite",
                   "-var", "restart", "restart/chute.10.restart"]


def test_one_rank_without_launcher_runs_lmp_alone_and_more_default_to_mpirun(monkeypatch):
    monkeypatch.setattr(os, "geteuid", lambda: 1000)
    assert run.lammps_command("in.chute", 1, "lmp", mpi="") == ["lmp", "-in", "in.chute", "-log", "none", "-nocite"]
    assert run.mpi_launch_prefix(1, None) == []
    assert run.mpi_launch_prefix(3, None) == ["mpirun", "-np", "3"]


@pytest.mark.parametrize("root", [True, False])
def test_allow_run_as_root_only_for_root_under_open_mpi(tmp_path, monkeypatch, root):
    monkeypatch.setattr(os, "geteuid", lambda: 0 if root else 1000)
    fake_program(tmp_path, "orterun")
    fake_program(tmp_path, "mpirun", target="orterun")          # Debian's alternatives link
    fake_program(tmp_path, "mpiexec.hydra")                     # MPICH: rejects the flag
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    assert run.is_open_mpi("mpirun") and not run.is_open_mpi("mpiexec.hydra")
    flag = ["--allow-run-as-root"] if root else []
    assert run.mpi_launch_prefix(2, "mpirun") == ["mpirun", *flag, "-np", "2"]
    assert run.mpi_launch_prefix(2, "mpiexec.hydra") == ["mpiexec.hydra", "-np", "2"]
    assert run.mpi_launch_prefix(2, "srun") == ["srun", "-n", "2"]


@pytest.mark.parametrize("case", ["stopped", "daemon_running", "not_ours"])
def test_slurm_stop_puts_its_own_config_aside_once_no_daemon_is_left(tmp_path, case):
    """scripts/slurm_stop.sh: with no slurmctld or slurmd left, the slurm.conf slurm_start.sh
    wrote is moved to the state folder (clients then fail at once instead of waiting
    MessageTimeout - 1 s for a gone controller); a running daemon's, or someone else's, stays."""
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    marker = "# written by segbench scripts/slurm_start.sh"
    bin_dir, state = tmp_path / "bin", tmp_path / "state"
    bin_dir.mkdir()
    # pgrep as the script asks it (pgrep -x NAME): a daemon running, or none
    pgrep = bin_dir / "pgrep"
    pgrep.write_text("#!/bin/sh\nexit %d\n" % (0 if case == "daemon_running" else 1))
    pgrep.chmod(0o755)
    conf = tmp_path / "slurm.conf"
    text = ("ClusterName=elsewhere\n" if case == "not_ours" else marker + "\nClusterName=segbench\n")
    conf.write_text(text)
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}", SEGBENCH_SLURM_STATE=str(state),
               SEGBENCH_SLURM_CONF=str(conf))
    done = subprocess.run(["bash", str(root / "scripts" / "slurm_stop.sh")], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    if case == "stopped":
        assert not conf.exists() and (state / "slurm.conf.stopped").read_text() == text
    else:
        assert conf.read_text() == text and not (state / "slurm.conf.stopped").exists()
