# Workbench: continuum models of multicomponent size segregation against LAMMPS DEM.
# Table of contents only; the stages live in workflow/rules/.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/accuracy_common.smk"
include: "workflow/rules/dem_resources.smk"
include: "workflow/rules/continuum.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/shear_common.smk"
include: "workflow/rules/shear.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/compare.smk"
include: "workflow/rules/verdicts.smk"
include: "workflow/rules/kinematic.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        all_targets,
