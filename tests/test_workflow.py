"""The Snakemake workflow: lint, whole-DAG dry runs for both variants, scene validation, and a
tiny end-to-end run (a tiny DEM scene and a model scene through comparison and report)."""

import shutil
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "tests" / "data" / "scenes"


def snakemake(*args, cwd=ROOT, check=True):
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), *args]
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def test_lint_is_clean():
    out = snakemake("--lint")
    assert "Congratulations, your workflow is in a good condition!" in out.stdout + out.stderr


def test_rule_files_are_snakefmt_formatted():
    """Snakemake's formatter leaves the Snakefile and every rule file as they are."""
    proc = subprocess.run([sys.executable, "-m", "snakefmt", "--check", "Snakefile", "workflow/"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.parametrize("variant", ["small", "paper"])
def test_whole_dag_dry_run(variant):
    out = snakemake("-n", "all", "one_seed", "--config", f"variant={variant}")
    text = out.stdout + out.stderr
    for rule in ("dem_run", "dem_bin", "model_tern_2_comp", "model_binary_r2", "model_matched", "compare",
                 "alpha_map"):
        assert f"\n{rule} " in text or f"{rule}  " in text, rule
    # the paper variant runs the 100 d boxes with the scene's MPI ranks
    assert f"tern-3-lnb.{variant}" in text and (f"tern-3.{variant}" in text) == (variant == "paper")
    # summary and verdicts gather the cases with a seed spread: none at the paper variant
    assert ("\nsummary " in text or "summary  " in text) == (variant == "small")


def test_default_run_leaves_one_seed_cases_to_their_target():
    """A DEM case with one seed has no DEM uncertainty, so no verdict: the default run leaves it
    out (its seeds go to the core set's power), the one_seed target runs it."""
    default = snakemake("-n").stdout
    one_seed = snakemake("-n", "one_seed").stdout
    for case in ("tern-3-lnb.small", "quat-2.small", "tern-2-comp-b.small"):
        assert f"results/{case}/dem/seed1/complete.json" not in default, case
        assert f"results/{case}/dem/seed1/complete.json" in one_seed, case
    for seed in range(1, 5):
        assert f"results/tern-1.5.small/dem/seed{seed}/complete.json" in default
    assert "results/tern-1.5.small/dem/seed5/complete.json" not in default   # four by the power rule
    assert "rule verdicts_case:" not in one_seed and "rule verdicts:" in default


def test_verify_config_gives_the_set_up_studies_three_seeds_a_side():
    """config/verify.yaml: each changed run of the scale study (on every core scene, each its own
    study that its own verdicts read) and each run of the base study with the reference's first
    three seeds, so that an effect can be resolved, and the base study on tern-3-lnb too; the
    default run has none of them (with one seed a side they resolve nothing)."""
    verify = snakemake("-n", "--configfile", "config/config.yaml", "config/verify.yaml").stdout
    default = snakemake("-n").stdout
    core = ("tern-1.5", "tern-2-snb", "tern-2-comp-a", "tern-2-lnb")
    for scene in core:
        for change in ("box16x16", "depth28", "depth28-noshear"):
            for seed in (1, 2, 3):
                run = f"results/{scene}.small-{change}/dem/seed{seed}/complete.json"
                assert run in verify, run
            assert f"results/{scene}.small-{change}/dem/seed4/complete.json" not in verify
        assert f"results/accuracy/dem_scale/{scene}.small/small_scale.png" in verify
    for case in ("tern-2-lnb.small-base1x1", "tern-2-lnb.small-base2x2"):
        for seed in (1, 2, 3):
            assert f"results/{case}/dem/seed{seed}/complete.json" in verify, (case, seed)
    assert "results/tern-3-lnb.small-base3x2/dem/seed3/complete.json" in verify
    # tern-3-lnb (one seed by default) runs three, for the verdicts on its restarted model
    for seed in (1, 2, 3):
        assert f"results/tern-3-lnb.small/dem/seed{seed}/complete.json" in verify
    assert "results/tern-3-lnb.small/dem/seed4/complete.json" not in verify
    assert "results/tern-3-lnb.small/dem/seed2/complete.json" not in default
    assert re.search(r"rule model_restart:\n(?:    .*\n)*?    wildcards: case=tern-3-lnb\.small\n", verify)
    # each case's verdicts read the study measured on itself, no other's; tern-3-lnb, no
    # reference, reads each reference's
    jobs = re.findall(r"^rule verdicts_case:\n    input: (.*)\n(?:    .*\n)*?    wildcards: case=(\S+)", verify,
                      re.MULTILINE)
    assert sorted(case for _, case in jobs) == sorted([f"{scene}.small" for scene in core] + ["tern-3-lnb.small"])
    for inputs, case in jobs:
        read = re.findall(r"results/accuracy/dem_scale/([^/]+)/small_scale\.csv", inputs)
        assert read == ([case] if case != "tern-3-lnb.small" else [f"{scene}.small" for scene in sorted(core)]), inputs
        assert ("results/tern-3-lnb.small/model_restart/timeseries.csv" in inputs) == (case == "tern-3-lnb.small")
    assert ".small-base" not in default and ".small-box" not in default and ".small-depth" not in default
    assert "results/accuracy/suites/" in default        # the solver's accuracy stays in the default run


def test_a_case_that_is_no_scale_reference_reads_every_reference_s_study(tmp_path):
    """accuracy.dem_scale.scenes: one study per reference in the run (a name not in it is left
    out); a reference's verdicts read its own study only, another case's every reference's (an
    effect is carried to it only where they agree)."""
    config = tmp_path / "scale.yaml"
    config.write_text("accuracy:\n  dem_scale: {enabled: true, scenes: [tern-2-snb, tern-1.5, no-such-scene]}\n"
                      "verdicts: {recorded_scale_studies: ''}\n")     # no records: the run's studies alone
    text = snakemake("-n", "--configfile", "config/config.yaml", str(config)).stdout
    studies = set(re.findall(r"wildcards: reference=(\S+)", text))
    assert studies == {"tern-1.5.small", "tern-2-snb.small"}
    jobs = re.findall(r"^rule (verdicts_case|verdicts_mutations):\n    input: (.*)\n(?:    .*\n)*?    wildcards: "
                      r"case=(\S+)", text, re.MULTILINE)
    read = {(rule, case): re.findall(r"results/accuracy/dem_scale/([^/]+)/small_scale\.csv", inputs)
            for rule, inputs, case in jobs}
    assert {case for _, case in read} == {"tern-1.5.small", "tern-2-snb.small", "tern-2-comp-a.small",
                                          "tern-2-lnb.small"}
    for (rule, case), studies_read in read.items():
        expected = [case] if case in studies else ["tern-1.5.small", "tern-2-snb.small"]
        assert studies_read == expected, (rule, case)
    assert "tern-2-lnb.small-box16x16" not in text


def test_a_recorded_scale_study_gives_its_case_s_verdicts_the_measured_set_up_rows(tmp_path):
    """verdicts.recorded_scale_studies, the study not running: a case whose DEM set-up is the one
    its record was measured on reads the record, the others read it as every reference's (carried
    only where two agree); a record of another set-up is named and not read; a damaged record
    stops the run before any job (exit 2, one line)."""
    import scene
    from analysis.verdicts.recorded import STUDY_FACTS, write_record

    table = tmp_path / "small_scale.csv"
    table.write_text("term,variant,baseline,observable,unit,t_compared,note,value,effect,noise,seeds_variant,"
                     "seeds_baseline,resolved\nbox,larger box,small,v_avg,relative,150,,0.1,-0.1,0.02,3,3,True\n")
    snb = scene.load_case(ROOT / "config/scenes/tern-2-snb.yaml", "tern-2-snb").at_variant("small")
    records = tmp_path / "records"
    for case, digest in (("tern-2-snb.small", snb.setup_digest()), ("tern-1.5.small", "0" * 16)):
        write_record(table, case, digest, records, measured="2026-12-24", commit="-", command="-", cpu_minutes=1.0)
    config = tmp_path / "records.yaml"
    config.write_text(f"verdicts:\n  recorded_scale_studies: {records}\n")
    proc = snakemake("-n", "--configfile", "config/config.yaml", str(config))
    jobs = re.findall(r"^rule verdicts_case:\n    input: (.*)\n(?:    .*\n)*?    wildcards: case=(\S+)", proc.stdout,
                      re.MULTILINE)
    read = {case: re.findall(r"\S*records/([^/]+)/small_scale\.csv", inputs) for inputs, case in jobs}
    assert read == {case: ["tern-2-snb.small"] for case in
                    ("tern-1.5.small", "tern-2-snb.small", "tern-2-comp-a.small", "tern-2-lnb.small")}
    assert "rule accuracy_dem_scale:" not in proc.stdout
    assert re.search(r"recorded_scale_studies: \S*tern-1.5.small/study.json: measured on another DEM set-up",
                     proc.stdout + proc.stderr)
    default = snakemake("-n").stdout          # the repository's own records, if any, are the default's
    assert "records/" not in default

    (records / "tern-1.5.small" / STUDY_FACTS).write_text("{")
    proc = snakemake("-n", "--configfile", "config/config.yaml", str(config), check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert [line for line in proc.stderr.splitlines() if line.startswith("error: ")] == [
        f"error: {records / 'tern-1.5.small' / STUDY_FACTS}: file: not JSON (Expecting property name enclosed "
        "in double quotes: line 1 column 2 (char 1))"]


def test_verify_paper_config_runs_the_core_set_at_the_paper_size_with_three_seeds(tmp_path):
    """config/verify-paper.yaml: the core set's paper variants (no small-variant set-up
    differences), seeds 1-3 each (config dem_seeds), verdicts; the other cases of the same files
    stay model cases, tern-3-lnb is left out; a DEM case name that is not there is refused."""
    text = snakemake("-n", "--configfile", "config/config.yaml", "config/verify-paper.yaml").stdout
    runs = set(re.findall(r"results/([^/ ]+)/dem/seed(\d+)/complete\.json", text))
    cases = {case for case, _ in runs if not case.startswith("calib-")}
    assert cases == {"tern-1.5.paper", "tern-2-snb.paper", "tern-2-comp-a.paper", "tern-2-lnb.paper"}
    assert {(case, seed) for case, seed in runs if case in cases} == {(c, s) for c in cases for s in "123"}
    assert "rule verdicts:" in text and "rule restart_scene:" in text
    assert "results/tern-2-comp-b/model/timeseries.csv" in text     # a model case only
    bad = tmp_path / "bad.yaml"
    bad.write_text("dem_cases: [tern-2-comp-z]\n")
    proc = snakemake("-n", "--configfile", "config/config.yaml", "config/verify-paper.yaml", str(bad), check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert [line for line in proc.stderr.splitlines() if line.startswith("error: ")] == [
        "error: config: dem_cases: no case ['tern-2-comp-z'] in the selected scene files"]
    # seeds for the named scenes only: the one named runs seeds 1-2, a name not there is refused
    named = snakemake("-n", "--configfile", "config/config.yaml", "--config", "dem_seeds={tern-2-snb: 2, quat-2: 2}").stdout
    runs = set(re.findall(r"results/([^/ ]+)/dem/seed(\d+)/complete\.json", named))
    assert {("tern-2-snb.small", "2"), ("quat-2.small", "2")} <= runs and ("tern-2-snb.small", "3") not in runs
    assert ("tern-1.5.small", "4") in runs and ("tern-2-comp-a.small", "3") in runs     # their own seeds
    assert re.search(r"rule verdicts_case:\n(?:    .*\n)*?    wildcards: case=quat-2\.small\n", named)
    proc = snakemake("-n", "--configfile", "config/config.yaml", "--config", "dem_seeds={tern-9: 3}", check=False)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert [line for line in proc.stderr.splitlines() if line.startswith("error: ")] == [
        "error: config: dem_seeds: no DEM case ['tern-9'] in the selected scene files"]


def test_every_job_of_a_dem_chain_before_its_run_has_the_run_s_priority():
    """Scene, bed and deck jobs take the priority of the case's longest DEM run: at priority 0 a
    0.3-s resolve_scene job waited behind every cell and chute and held tern-3-lnb's 13-min run
    (the second longest) back to the end of the default run (2026-12-18)."""
    import re

    text = snakemake("-n", "--forceall", "all", "one_seed").stdout   # every job, whatever results exist
    jobs = {}
    for block in re.split(r"\n(?=\[\w{3} \w{3})", text):
        rule, case = re.search(r"rule (\w+):", block), re.search(r"wildcards: case=(\S+?)(?:,|\n)", block)
        if rule and case:
            priority = re.search(r"priority: (\S+)", block)
            jobs.setdefault(case.group(1), {}).setdefault(rule.group(1), set()).add(
                float(priority.group(1)) if priority else 0.0)
    runs = {case: max(r["dem_run"]) for case, r in jobs.items() if "dem_run" in r}
    assert len(runs) >= 20 and "tern-3-lnb.small" in runs and "calib-mono-th25.small" in runs
    for case, priority in runs.items():
        assert priority > 0, case
        for rule in ("resolve_scene", "dem_deck"):
            assert jobs[case].get(rule, {priority}) == {priority}, (case, rule)


def test_continuum_target_needs_no_dem():
    text = "".join(snakemake("-n", "continuum").stdout)
    assert "dem_run" not in text and "model_matched" not in text and "resolve_scene" in text   # the alpha map's
    # one job per scene file of model-only cases, overlays included
    assert "model_reduced_quat " in text and "results/figures/reduced-quat/overlays.png" in text


def test_model_only_scene_has_no_dem_jobs():
    text = snakemake("-n", "--config", f"scenes_dir={TINY}", "scenes=[tiny-model]").stdout
    assert "dem_deck" not in text and "model_tiny_model " in text


def test_overlays_are_the_ones_the_scene_file_declares(tmp_path):
    """A scene file's ``overlays`` make its job draw them; a file of cases without them gets none,
    whatever its case names (no pairing by name)."""
    folder = tmp_path / "scenes"
    folder.mkdir()
    text = (TINY / "tiny-model.yaml").read_text() + "cases: {x-a: {}, x-b: {model: {evolve: [L, M]}}}\n"
    (folder / "plain.yaml").write_text(text.replace("name: tiny-model", "name: plain"))
    (folder / "paired.yaml").write_text(text.replace("name: tiny-model", "name: paired")
                                        + "overlays: [{name: x, cases: [x-b, x-a]}]\n")
    out = snakemake("-n", "--config", f"scenes_dir={folder}").stdout
    assert "results/figures/paired/overlays.png" in out and "results/figures/paired/overlays.csv" in out
    assert "results/figures/plain/overlays" not in out and "results/figures/plain/ycom.png" in out


def test_invalid_scene_stops_before_any_job(tmp_path):
    bad = tmp_path / "scenes"
    bad.mkdir()
    text = (TINY / "tiny-model.yaml").read_text().replace("fraction: 0.4", "fraction: 0.5")
    (bad / "broken.yaml").write_text(text)
    out = snakemake("-n", "--config", f"scenes_dir={bad}", check=False)
    assert out.returncode != 0
    msg = out.stdout + out.stderr
    assert "broken.yaml" in msg and "species" in msg and "sum to 1" in msg


def _chromium():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-dev-shm-usage"):
        opts.add_argument(flag)
    opts.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    return webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"), options=opts)


def open_report_in_chromium(report):
    """Load the report in headless Chromium; return the page text and each embedded PNG's decoded size."""
    from selenium.webdriver.support.ui import WebDriverWait

    driver = _chromium()
    try:
        driver.get(Path(report).resolve().as_uri())
        WebDriverWait(driver, 30).until(lambda d: "DEM vs model" in d.find_element("tag name", "body").text)
        text = driver.find_element("tag name", "body").text
        sizes = driver.execute_async_script("""
            const done = arguments[arguments.length - 1];
            const pngs = Object.entries(results).filter(([k, v]) => v.mime_type === 'image/png');
            Promise.all(pngs.map(([k, v]) => new Promise(ok => {
                const img = new Image();
                img.onload = () => ok([k, img.naturalWidth, img.naturalHeight]);
                img.onerror = () => ok([k, 0, 0]);
                img.src = v.data_uri;
            }))).then(done);""")
    finally:
        driver.quit()
    return text, {k: (w, h) for k, w, h in sizes}


def verdict_rows_in_chromium(page):
    """(case, seeds, verdict, row colour) of each row of the verdict table, as Chromium renders it."""
    driver = _chromium()
    try:
        driver.get(Path(page).resolve().as_uri())
        rows = driver.find_elements("css selector", "table#verdicts tr")[1:]
        out = []
        for row in rows:
            cells = row.find_elements("tag name", "td")
            out.append((cells[0].text, cells[1].text, cells[2].text, row.value_of_css_property("background-color")
                        .replace("rgba", "rgb").replace(", 1)", ")")))
            # the case links to its figure, embedded further down the page
            target = cells[0].find_element("tag name", "a").get_attribute("href").split("#")[1]
            assert driver.find_element("id", target).find_elements("xpath", "following-sibling::img[1]")
    finally:
        driver.quit()
    return out


@pytest.mark.lammps
@pytest.mark.slow
def test_tiny_end_to_end_through_comparison_and_report(tmp_path):
    import pandas as pd

    # the accuracy study and suites, the calibration: tests of their own (run here from tmp_path,
    # config/calibration would not be found, and a calibration without scenes is refused)
    no_accuracy = tmp_path / "no_accuracy.yaml"
    no_accuracy.write_text("accuracy: {enabled: false}\ncalibration: {enabled: false}\n")
    common = ("--configfile", str(ROOT / "config/config.yaml"), str(no_accuracy), "--config", f"scenes_dir={TINY}")
    snakemake(*common, "--cores", "2", cwd=tmp_path)
    res = tmp_path / "results"
    dem_ts = pd.read_csv(res / "tiny-dem.small/dem/timeseries.csv")
    model_ts = pd.read_csv(res / "tiny-dem.small/model/timeseries.csv")
    assert {"t", "h", "v_avg", "phi_avg", "y_com_L", "y_com_S"} <= set(dem_ts.columns)
    assert list(model_ts.columns) == ["t", "h", "v_avg", "phi_avg", "y_com_L", "y_com_S"]
    # the tilted layer keeps flowing: untilted, its start-up shear (v_avg 0.5) would stop within
    # about v / (mu g) ~ 1 time unit; tilted, it settles near its own steady speed (0.3-0.4 here),
    # from above or below depending on a sphere more or less (whether it sped up was luck)
    assert dem_ts["t"].iloc[-1] == pytest.approx(4.0) and dem_ts["v_avg"].min() > 0.2
    # the matched model holds the DEM's material: h_min phi_max = DEM solid volume per base area
    import yaml
    phi_max = yaml.safe_load((res / "tiny-dem.small/scene.yaml").read_text())["parameters"]["values"]["phi_max"]
    import json
    model_run = json.loads((res / "tiny-dem.small/model/run.json").read_text())
    assert model_run["solid_depth"] == pytest.approx(dem_ts["solid_depth"].iloc[0], rel=1e-9)
    # ...and starts sheared as the DEM layer (the small variant's start-up shear): h(0) dilated
    assert model_ts["h"].iloc[0] * phi_max > model_run["solid_depth"]
    summary = pd.read_csv(res / "summary.csv")
    assert summary["scene"].tolist() == ["tiny-dem.small"] and summary["ycom_max_L"].iloc[0] < 1.0
    assert not (res / "tiny-model.small").exists()          # a model-only scene has no DEM case
    # verdicts: both seeds in the DEM mean, every observable judged against a measured budget
    assert dem_ts["n_seeds"].eq(2).all()
    table = pd.read_csv(res / "verdicts.csv")
    # no set-up study ran: the only set-up rows are the slip limit's, on the flow
    setup = table[table["kind"] == "set-up"]
    assert set(setup["setup_term"]) == {"base_slip_limit"} and set(setup["observable"]) == {"v_avg", "h"}
    verdicts = table[(table["kind"] == "verdict") & (table["model"] == "coupled")]
    assert set(verdicts["observable"]) == {"y_com_L", "y_com_S", "v_avg", "phi_avg", "h",
                                           "f_L(y) at t=4", "f_S(y) at t=4"}     # the last profiles too
    limited = set(verdicts.loc[verdicts["verdict"] == "set-up limited", "observable"])
    assert limited == ({"v_avg", "h"} if verdicts["base_slip_excess"].iloc[0] > 0.03 else set())
    assert set(verdicts["verdict"]) <= {"agrees", "deviates", "inconclusive", "set-up limited"}
    # the segregation judged on the DEM's own flow too: its y_com and f_i, not its (the DEM's) flow
    kinematic_rows = table[table["model"] == "segregation given the DEM flow"]
    assert set(kinematic_rows["observable"]) == {"y_com_L", "y_com_S", "f_L(y) at t=4", "f_S(y) at t=4"}
    assert (kinematic_rows["u_D"] > 0).all() and (kinematic_rows["u_input"] > 0).all()
    kinematic_ts = pd.read_csv(res / "tiny-dem.small/kinematic/timeseries.csv")
    flow = pd.read_csv(res / "tiny-dem.small/dem/flow.csv").groupby("t")["h"].first()
    # its layer is the DEM's: h(t) interpolated in time between the DEM frames (to the 8 digits written)
    np.testing.assert_allclose(kinematic_ts["h"], np.interp(kinematic_ts["t"], flow.index, flow.to_numpy()),
                               rtol=2e-8)
    assert (res / "tiny-dem.small/compare/kinematic_ycom.png").stat().st_size > 10_000
    # the validation comparison: each part of u_val measured, nothing else in it, the power beside it
    assert (verdicts["u_D"] > 0).all() and (verdicts["u_input"] > 0).all() and (verdicts["u_num"] > 0).all()
    assert ((verdicts["u_val"] ** 2 - verdicts["u_D"] ** 2 - verdicts["u_input"] ** 2 - verdicts["u_num"] ** 2).abs()
            < 1e-4 * verdicts["u_val"] ** 2).all()
    assert ((verdicts["t"] - verdicts["E"] / verdicts["u_val"]).abs() < 1e-4 * verdicts["t"].abs() + 1e-9).all()
    assert (verdicts["dof"] >= 1).all() and (verdicts["detectable"] > verdicts["k"] * verdicts["u_val"]).all()
    assert ((verdicts["interval_high"] - verdicts["interval_low"]) / 2 - verdicts["k"] * verdicts["u_val"]).abs().max() \
        < 1e-4 * verdicts["u_val"].max()
    agrees = verdicts[verdicts["verdict"] == "agrees"]
    assert (agrees["detectable"] <= 0.5 * agrees["signal"].abs()).all()
    assert agrees["note"].str.contains("agrees within").all()
    numerical = pd.read_json(res / "tiny-dem.small/model/numerical.json", typ="series")
    assert numerical["refined_cells"] == 2 * numerical["cells"]
    # the mutation table: every injected error judged on every observable, with a reason where none flipped
    mutations = pd.read_csv(res / "mutations.csv")
    assert set(mutations["perturbation"]) == {"segregation drag x 1.3", "segregation drag / 1.3", "mu_s + 3 sd"}
    assert len(mutations) == 3 * len(verdicts) and mutations["why"].notna().all()
    series = mutations[~mutations["observable"].str.startswith("f_")]
    assert ((series["null_agreement"] > 0.9) & (series["null_agreement"] <= 1)).all()
    slip = pd.read_csv(res / "tiny-dem.small/compare/base_slip.csv")
    assert (slip["t"] > 0).all() and (slip["v_first_dem"] >= 0).all()
    assert verdicts["base_slip_fraction"].iloc[0] == pytest.approx(slip["slip_fraction"].max())
    # every job that ran wrote a Snakemake benchmark at its log's path (results/benchmarks/<log>.tsv)
    logs = sorted(p.relative_to(tmp_path / "logs").with_suffix(".tsv") for p in (tmp_path / "logs").rglob("*.log"))
    assert {"tiny-dem.small/dem_run_seed1.tsv", "figures/tiny-model/model.tsv", "tiny-dem.small/continuum.tsv",
            "tiny-dem.small/verdicts.tsv", "verdicts.tsv"} <= {str(p) for p in logs}
    for rel in logs:
        bench = pd.read_csv(res / "benchmarks" / rel, sep="\t")
        assert len(bench) == 1 and bench["s"].iloc[0] >= 0 and bench["cpu_time"].iloc[0] >= 0, rel
    band = pd.read_csv(res / "tiny-dem.small/model/band.csv")
    assert band["t"].tolist() == model_ts["t"].tolist() and (band.drop(columns="t") >= 0).all().all()
    # from the dilation alone at the start (phi_max's sd), growing as the layer flows and segregates
    # (by how much depends on the committed set's sds: 6x with the set before 2026-12-15, 1.7x after)
    assert band["y_com_L"].iloc[-1] > band["y_com_L"].iloc[0] > 0 and band["v_avg"].iloc[-1] > 0

    snakemake(*common, "--report", "report.html", cwd=tmp_path)
    text, sizes = open_report_in_chromium(tmp_path / "report.html")
    assert "Model (paper size)" in text and "UNCALIBRATED" in text
    assert "System Message" not in text          # docutils' complaint about a caption's reST
    figures = {k for k in sizes if k.endswith(".png")}
    assert {"results/tiny-dem.small/compare/ycom.png", "results/tiny-dem.small/compare/profiles.png",
            "results/figures/tiny-model/ycom.png"} <= figures
    assert all(w > 100 and h > 100 for w, h in sizes.values()), sizes
    assert "1. Verdicts" in text
    rows = verdict_rows_in_chromium(res / "verdicts.html")
    assert [r[0] for r in rows] == ["tiny-dem.small"]
    case, seeds, worst, colour = rows[0]
    assert seeds == "2" and worst in {"agrees", "deviates", "inconclusive"}
    assert colour == {"agrees": "rgb(200, 230, 201)", "deviates": "rgb(255, 205, 210)",
                      "inconclusive": "rgb(255, 243, 196)"}[worst]


@pytest.mark.lammps
@pytest.mark.slow
def test_tiny_scale_and_roughness_studies_give_the_verdicts_their_terms(tmp_path):
    """The DEM scale study on a tiny scene whose paper depth (7) exceeds its small depth (5):
    the larger-base, paper-depth and no-start-shear runs each with a matched model, the terms
    table, and the verdicts carrying each term as its own column with the table's value."""
    import numpy as np
    import pandas as pd
    import yaml

    scenes_dir = tmp_path / "scenes"
    scenes_dir.mkdir()
    data = yaml.safe_load((TINY / "tiny-dem.yaml").read_text())
    data.update(name="tiny-scale", figure="tiny-scale", depth=7)
    (scenes_dir / "tiny-scale.yaml").write_text(yaml.safe_dump(data))
    config = tmp_path / "scale.yaml"
    config.write_text(yaml.safe_dump({
        "scenes": ["tiny-scale"], "calibration": {"enabled": False},
        "accuracy": {"enabled": True, "scenes": [],
                     "dem_scale": {"enabled": True, "scenes": ["tiny-scale"], "t_end": 2, "larger_base": [8, 8],
                                   "second_seed": 3},
                     "base_roughness": {"enabled": True, "scenes": ["tiny-scale"], "t_end": 2,
                                        "bases": [{"d": 1.0, "layers": 1}]}}}))
    snakemake("--configfile", str(ROOT / "config/config.yaml"), str(config), "--config", f"scenes_dir={scenes_dir}",
              "--cores", "2", "results/verdicts.csv", "results/accuracy/dem_scale/tiny-scale.small/small_scale.csv",
              "results/accuracy/base_roughness/roughness.png", cwd=tmp_path)
    res = tmp_path / "results"
    # the base study: the scene's own base (the default: two layers of the largest species'
    # spheres) first, then the other (one layer of d_s spheres), short runs of one seed each
    rough = pd.read_csv(res / "accuracy/base_roughness/roughness.csv")
    assert rough["base_d"].tolist() == [1.5, 1.0] and rough["base_layers"].tolist() == [2.0, 1.0]
    assert np.allclose(rough["t_compared"], 2.0)
    assert rough["scene"].tolist() == ["tiny-scale.small"] * 2 and rough["own_base"].tolist() == [True, False]
    assert rough["within_limit"].tolist() == (rough["slip_excess"] <= 0.03).tolist()
    assert rough["v_avg_dem_change"].iloc[0] == 0.0 and (rough["dem_s_per_time"] > 0).all()
    assert rough["seeds"].tolist() == [1, 1]
    assert (rough["base_spheres"] > 0).all()
    # the table is written at 6 significant digits
    # the slip excess is the verdicts' (the largest over the profile times): at least the mean one
    assert (rough["slip_excess"] >= rough["slip_fraction_mean"] - rough["model_fraction_mean"] - 2e-6).all()
    assert ((rough["slip_fraction_mean"] > 0) & (rough["slip_fraction_mean"] < 1.5)).all()
    assert ((rough["model_fraction_mean"] >= 0) & (rough["model_fraction_mean"] < rough["slip_fraction_max"] + 1)).all()
    terms = pd.read_csv(res / "accuracy/dem_scale/tiny-scale.small/small_scale.csv")
    assert set(terms["term"]) == {"box", "depth", "start_shear"}
    assert set(terms["observable"]) == {"y_com_L", "y_com_S", "v_avg", "phi_avg", "h"}
    assert np.allclose(terms["t_compared"], 2.0)
    for _, row in terms.iterrows():       # a value, or the reason there is none
        assert (np.isfinite(row["value"]) and row["value"] >= 0) or "did not flow" in str(row["note"])
    # the paper-depth runs: their model holds their own DEM layer (7 d_s deep, not 5)
    for case in ("tiny-scale.small-depth7", "tiny-scale.small-depth7-noshear"):
        dem_ts = pd.read_csv(res / case / "dem/timeseries.csv")
        model_ts = pd.read_csv(res / case / "model/timeseries.csv")
        assert model_ts["h"].iloc[0] == pytest.approx(dem_ts["h"].iloc[0], rel=0.15) and model_ts["h"].iloc[0] > 6
    table = pd.read_csv(res / "verdicts.csv")
    # the set-up effects are rows of their own, never in u_val; measured on this case, so they apply here
    setup = table[table["kind"] == "set-up"].set_index(["setup_term", "observable"])
    assert {"small_scale_box", "small_scale_depth", "small_scale_start_shear", "base_slip_limit"} == \
        set(setup.index.get_level_values(0))
    box = terms[terms["term"] == "box"].set_index("observable")
    assert setup.loc[("small_scale_box", "y_com_L"), "setup_effect"] == pytest.approx(box.loc["y_com_L", "effect"],
                                                                                       rel=1e-5)
    assert setup.loc[("small_scale_box", "y_com_L"), "setup_applies"] == "measured on this case"
    # one-seed variants: not resolved, however large (3 seeds a side are needed)
    assert not setup["setup_resolved"].astype(bool).any()
    dem_ts = pd.read_csv(res / "tiny-scale.small/dem/timeseries.csv")
    level = np.sqrt(np.mean(dem_ts["v_avg"] ** 2))
    if np.isfinite(box.loc["v_avg", "effect"]):
        assert setup.loc[("small_scale_box", "v_avg"), "setup_effect"] == pytest.approx(
            box.loc["v_avg", "effect"] * level, rel=0.05)
    verdicts = table[table["kind"] == "verdict"].set_index("observable")
    # the slip limit: the flow (v_avg, h) set-up limited where this run's base slips beyond 0.03 of
    # its surface velocity, the segregation judged whatever the base does
    excess = float(verdicts["base_slip_excess"].iloc[0])
    assert np.isfinite(excess)
    for obs in ("v_avg", "h"):
        assert setup.loc[("base_slip_limit", obs), "verdict"] == ("over the limit" if excess > 0.03 else "within the limit")
        assert (verdicts.loc[obs, "verdict"] == "set-up limited") == (excess > 0.03)
    assert (verdicts.drop(index=["v_avg", "h"])["verdict"] != "set-up limited").all()


def test_derived_accuracy_runs_are_checked_at_dag_time(tmp_path):
    """The scale and base studies' short runs of config/verify.yaml resolve (no model restart past
    their end: tern-2-lnb restarts its own run's model at its well-mixed point), and a study that
    could not run (a rougher base too wide for the small box) stops the DAG with one line, exit 2."""
    import yaml

    from scene import load_case

    lnb = load_case(ROOT / "config/scenes/tern-2-lnb.yaml", "tern-2-lnb", "small",
                    {"t_end": 150, "dem": {"restart_model_at": None, "base_roughness": {"d": 2.0, "layers": 2.0}}})
    assert lnb.t_end == 150 and lnb.dem["restart_model_at"] is None
    text = snakemake("-n", "-F", "--cores", "1", "--configfile", "config/config.yaml", "config/verify.yaml").stdout
    # the base study: every core scene on its own base (two layers of its largest spheres), on the
    # single layer of d_s spheres and on two layers of them
    for case in ("tern-1.5", "tern-2-snb", "tern-2-comp-a", "tern-2-lnb"):
        largest = "1.5" if case == "tern-1.5" else "2"
        for base in (f"{largest}x2", "1x1", "1x2"):
            assert f"results/{case}.small-base{base}/dem/seed1/in.chute" in text, (case, base)
    assert "results/tern-1.5.small-depth28-noshear/dem/seed1/in.chute" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"accuracy": {"base_roughness": {"enabled": True, "bases": [{"d": 3.0, "layers": 1}]}}}))
    proc = snakemake("-n", "--cores", "1", "--configfile", str(ROOT / "config/config.yaml"), str(bad), check=False)
    refusals = [line for line in proc.stderr.splitlines() if line.startswith("error: ")]
    assert proc.returncode == 2 and "Traceback" not in proc.stderr, proc.stderr[-2000:]
    assert refusals == [
        "error: config accuracy (tern-1.5.small-base3x1): dem.base_roughness.d: base sphere diameter 3 is wider "
        "than a quarter of the dem.base 8 d_s (the base needs several spheres across)"]


# --- benchmarks/run_cost.py: the cost of each part of a run, from the jobs' benchmark files ---------
def _run_cost(*args):
    return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "run_cost.py"), *map(str, args), "--no-record"],
                          capture_output=True, text=True)


def test_run_cost_sums_the_jobs_by_part_of_the_run(tmp_path):
    header = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
    jobs = {"tern-1.5.small/dem_run_seed1.tsv": (600.0, 590.0), "tern-1.5.small/dem_run_seed2.tsv": (300.0, 290.0),
            "tern-1.5.small-box16x16/dem_run_seed1.tsv": (120.0, 110.0),
            "calib-mono-th25.small/dem_run_seed1.tsv": (60.0, 59.0),
            "shear/shear-mono-I0.1/run_seed1.tsv": (30.0, 29.0), "figures/tern-1.5/model.tsv": (6.0, 5.0),
            "tern-1.5.small/dem_bin.tsv": (12.0, 2.0)}
    for rel, (wall, cpu) in jobs.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(header + f"{wall}\t0:00:00\t1\t1\t1\t1\t0\t0\t90\t{cpu}\n")
    done = _run_cost(tmp_path, "--wall", 600)
    assert done.returncode == 0, done.stderr
    rows = {line.split(" | ")[0].lstrip("| "): line for line in done.stdout.splitlines() if line.startswith("| ")}
    assert rows["DEM: scene runs"].startswith("| DEM: scene runs | 2 | 15.0 | 14.7 | tern-1.5.small/dem_run_seed1.tsv (10.0)")
    assert "| 1 | 2.0 |" in rows["accuracy: DEM studies"] and "| 1 | 1.0 |" in rows["calibration: chutes"]
    assert "| 1 | 0.5 |" in rows["calibration: shear cells"] and "| 1 | 0.1 |" in rows["model: scenes, figures, work-precision"]
    assert rows["all"].startswith("| all | 7 | 18.8 |")
    assert "fills 94 % of the cores" in done.stdout            # 1128 s of jobs in 2 x 600 s


def test_run_cost_refuses_a_missing_folder_and_a_foreign_file(tmp_path):
    missing = _run_cost(tmp_path / "none")
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "a.tsv").write_text("foo\tbar\n1\t2\n")
    foreign = _run_cost(tmp_path / "x")
    for done, field in ((missing, "folder"), (foreign, "s, cpu_time")):
        assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
        assert f": {field}: " in done.stderr and "Traceback" not in done.stderr


def test_figure_cost_counts_each_figure_s_axes_and_refuses_a_missing_scene(tmp_path):
    """benchmarks/figure_cost.py on the one case of tern-1.5 (coarse grid): y_com one panel,
    profiles one per species, v_avg a panel and its phi_avg inset."""
    import re
    import subprocess
    import sys

    def cost(*args):
        return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "figure_cost.py"), *args, "--no-record"],
                              capture_output=True, text=True, cwd=tmp_path)

    done = cost(str(ROOT / "config" / "scenes" / "tern-1.5.yaml"), "--cells", "16", "--repeats", "1", "--dpi", "50")
    assert done.returncode == 0, done.stderr
    axes = dict(re.findall(r"(\w+): CPU [\d.]+ s, (\d+) axes", done.stdout))
    assert axes == {"ycom": "1", "profiles": "3", "vavg": "2"}
    assert "tern-1.5: 1 cases" in done.stdout
    missing = cost(str(tmp_path / "none.yaml"))
    assert missing.returncode == 2 and len(missing.stderr.strip().splitlines()) == 1
    assert "none.yaml: no such scene file" in missing.stderr and "Traceback" not in missing.stderr


def caption_text(name: str, params) -> str:
    """A report caption's reST as Snakemake's report renders its Jinja (trim_blocks, lstrip_blocks)."""
    import types

    import jinja2

    env = jinja2.Environment(trim_blocks=True, lstrip_blocks=True)
    return env.from_string((ROOT / "workflow" / "report" / name).read_text()).render(
        snakemake=types.SimpleNamespace(params=params, wildcards=types.SimpleNamespace(case="tern-3-lnb.small")))


def render_caption(name: str, params) -> str:
    """A report caption as Snakemake renders it: :func:`caption_text`, then docutils' HTML."""
    from docutils.core import publish_parts

    return publish_parts(caption_text(name, params), writer="html")["body"]


def test_phi_composition_caption_is_valid_restructured_text():
    """Its two lists followed a paragraph line without a blank line: docutils printed "Unexpected
    indentation" into the full default run's report (2026-12-18)."""
    import types

    params = types.SimpleNamespace(
        table=[{"model": "phi_max (paper)", "chi_phi": 0.24, "rms_f_L": 0.074},
               {"model": "phi_max(f)", "chi_phi": 0.24, "rms_f_L": 0.068}],
        gap=[{"measure": "rms_f_L", "baseline": "0.0736", "alternative": "0.0678", "ratio": "0.92"},
             {"measure": "ycom_rms_M", "baseline": "0.758", "alternative": "1.09", "ratio": "1.44"}])
    html = render_caption("phi_composition.rst", params)
    assert "system-message" not in html
    assert html.count("<li>") == 4 and "(ratio 0.92, narrower)" in html and "(ratio 1.44, not narrower)" in html


def test_calibration_caption_ends_its_list_before_the_next_paragraph():
    import types

    fit = {"residuals_by_I": [{"I_low": 0.01, "I_high": 0.1, "source": "shear", "n": 3, "mu_residual": 0.05,
                               "mu_residual_se": 0.01, "phi_residual": 0.002}]}
    html = render_caption("calibration_joint.rst", types.SimpleNamespace(fit=fit))
    assert "system-message" not in html and "<p>The committed set" in html


def test_no_caption_loses_a_line_break_to_an_inline_block_tag():
    """Snakemake renders captions with trim_blocks and lstrip_blocks: a block tag ending a line of
    text eats that line's newline, gluing the next line (a list item, a paragraph) onto it (such
    a tag needs ``+%}`` unless nothing follows), and one starting an indented line of text strips
    the indentation that keeps the line inside its list item (it needs ``{%+``)."""
    import re

    for path in sorted((ROOT / "workflow" / "report").glob("*.rst")):
        lines = path.read_text().rstrip("\n").split("\n")
        for k, line in enumerate(lines):
            if re.fullmatch(r"\s*(\{%[^%]*%\})+", line):
                continue                                  # a line of tags only: trimmed away, as meant
            if k < len(lines) - 1 and re.search(r"\S.*\{%[^%]*[^+%]%\}$", line):
                raise AssertionError(f"{path.name}:{k + 1}: a block tag ends a line of text (use +%}}): {line!r}")
            if re.match(r"\s+\{%[^+]", line):
                raise AssertionError(f"{path.name}:{k + 1}: a block tag starts an indented line (use {{%+): {line!r}")


def test_overlay_caption_renders_the_scene_file_s_overlays_and_their_differences():
    """The overlays reach the caption as the scene file lists them ({name, cases, legend}); the
    caption iterated a mapping and stopped the full default run's report (2026-12-18)."""
    import types

    params = types.SimpleNamespace(stem="binary-r2", overlays=[
        {"name": "N vs N-1", "cases": ["r2-full", "r2-solveS"], "legend": ["N", "N-1"]}],
        overlay_rows=[{"pair": "N vs N-1", "species": "S", "max_abs_diff_y_com": "0.0012"},
                      {"pair": "other", "species": "L", "max_abs_diff_y_com": "9"}])
    text = caption_text("overlay.rst", params)
    assert "**N vs N-1**: r2-full (lines) and r2-solveS (symbols); S 1.20e-03." in text
    assert "9.00e+00" not in text


def test_continuum_grid_applies_overrides_to_reference_and_points_and_refuses_bad_ones(tmp_path):
    """benchmarks/continuum_grid.py --set: a short tern-1.5 (t_end 40) at 12 cells against 48
    has an error of a coarse grid (above round-off, below a diameter); the same grid as the
    reference has none; an unknown field, a non-flowing angle and a bad point are refused in one
    line, before any solve."""
    import re

    def grid(*args):
        return subprocess.run([sys.executable, str(ROOT / "benchmarks" / "continuum_grid.py"),
                               str(ROOT / "config" / "scenes" / "tern-1.5.yaml"), *args, "--repeats", "1",
                               "--no-record"], capture_output=True, text=True, cwd=tmp_path)

    done = grid("12", "48:2:1e-7", "default", "12:2:1e-4:4", "12:2:1e-4::exact", "--ref-cells", "48",
                "--set", "t_end=40")
    assert done.returncode == 0, done.stderr
    errors = [float(e) for e in re.findall(r"max \|y_com - ref\| ([\d.e+-]+) d_s", done.stdout)]
    assert len(errors) == 5 and 1e-6 < errors[0] < 1.0
    # "default": the scene file's own numerics (tern-1.5 names none: the schema's 224 cells)
    assert re.findall(r"^ +(\d+) cells", done.stdout, re.M) == ["12", "48", "224", "12", "12"]
    # the fourth field is the face order, the fifth the dilatancy Jacobian (which changes the
    # convergence, not the solution)
    assert re.findall(r"face order (\d), (\w+) dilatancy", done.stdout)[3:] == [("4", "frozen"), ("2", "exact")]
    assert 0 < errors[3] < 1.0 and errors[3] != errors[0]
    assert abs(errors[4] - errors[0]) < 1e-3 * errors[0]
    # the point with the reference's own grid and tolerances is the reference (atol differs only)
    assert errors[1] < 1e-3 * errors[0]
    # a scene's step cap (model.numerics.max_step) is named on both lines, and taken: at least
    # t_end / 0.2 = 200 steps, more than twice the RHS the point took uncapped
    capped = grid("12", "--ref-cells", "48", "--set", "t_end=40", "--set", "model.numerics.max_step=0.2")
    assert capped.returncode == 0, capped.stderr
    assert capped.stdout.count("max step 0.2:") == 2 and "max step" not in done.stdout
    rhs = [int(n) for n in re.findall(r"(\d+) RHS", done.stdout + capped.stdout)]
    assert rhs[-1] > max(200, 2 * rhs[0])
    for args, field in ((("12", "--set", "model.nonsense=3"), "model.nonsense"), (("12", "--set", "theta=5"), "theta"),
                        (("12:0.8",), "surface_refinement"), (("12x3",), "point '12x3'"),
                        (("12:2:1e-4:3",), "face_order"), (("12:2:1e-4:2:dense",), "dilatancy_jacobian")):
        refused = grid(*args)
        assert refused.returncode == 2 and len(refused.stderr.strip().splitlines()) == 1, refused.stderr
        assert field in refused.stderr and "Traceback" not in refused.stderr


@pytest.mark.lammps
def test_a_scene_file_edit_that_leaves_the_deck_unchanged_keeps_the_finished_dem_run(tmp_path):
    """A comment edited in a scene file reruns the scene's jobs (Snakemake goes by file times),
    and the deck rule writes the same deck again: the finished LAMMPS run is kept and reused, its
    dumps untouched and its cost the first run's. A changed deck runs afresh."""
    import json

    import yaml

    scenes_dir = tmp_path / "scenes"
    scenes_dir.mkdir()
    scene_file = scenes_dir / "tiny-dem.yaml"
    scene_file.write_text((TINY / "tiny-dem.yaml").read_text())
    config = tmp_path / "config.yaml"
    config.write_text("scenes: [tiny-dem]\naccuracy: {enabled: false}\ncalibration: {enabled: false}\n")
    target = "results/tiny-dem.small/dem/seed1/complete.json"
    common = ("--configfile", str(ROOT / "config/config.yaml"), str(config), "--config", f"scenes_dir={scenes_dir}",
              "--cores", "1", target)
    snakemake(*common, cwd=tmp_path)
    run = tmp_path / "results/tiny-dem.small/dem/seed1"
    dumps = {p.name: p.stat().st_mtime_ns for p in (run / "dump").iterdir()}
    first = json.loads((tmp_path / target).read_text())
    assert len(dumps) == 9 and first["wall_time_s_this_attempt"] > 0

    scene_file.write_text(scene_file.read_text() + "# a comment added later\n")
    again = snakemake(*common, cwd=tmp_path)
    assert "rule dem_deck" in again.stderr and "rule dem_run" in again.stderr   # the jobs did rerun
    assert {p.name: p.stat().st_mtime_ns for p in (run / "dump").iterdir()} == dumps
    assert "reused" in (tmp_path / "logs/tiny-dem.small/dem_run_seed1.log").read_text()
    reused = json.loads((tmp_path / target).read_text())
    # the rerun job is one more attempt that ran nothing: the run's cost stays the first run's
    assert reused["complete"] and reused["attempts"][:-1] == first["attempts"]
    assert reused["attempts"][-1]["finished"] and reused["attempts"][-1]["resumed_from"] is None
    assert 0 <= reused["wall_time_s_all_attempts"] - first["wall_time_s_all_attempts"] < 5.0

    data = yaml.safe_load(scene_file.read_text())
    data["dem"]["small"]["t_end"] = 3
    scene_file.write_text(yaml.safe_dump(data))
    snakemake(*common, cwd=tmp_path)
    rerun = json.loads((tmp_path / target).read_text())
    assert len(list((run / "dump").iterdir())) == 7 and rerun["t_end"] == 3
    assert len(rerun["attempts"]) == 1 and rerun["attempts"][0]["started"] >= first["attempts"][0]["started"]
