# One target per paper scene: `snakemake results/scenes/<figure>.done` builds everything of it.


rule scene:
    input:
        scene_targets,
    output:
        touch("results/scenes/{figure}.done"),
    localrule: True
