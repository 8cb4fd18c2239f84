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
