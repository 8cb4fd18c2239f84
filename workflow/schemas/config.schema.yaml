$schema: "https://json-schema.org/draft/2020-12/schema"
description: workflow configuration (config/config.yaml); scenes have their own schema in scene/scene.schema.yaml
type: object
additionalProperties: false
properties:
  scenes_dir:
    type: string
    default: config/scenes
  scenes:
    type: array
    items: {type: string}
    default: []
    description: scene file stems to run; empty means every file in scenes_dir
  variant:
    type: string
    enum: [small, paper]
    default: small
  dem:
    type: boolean
    default: true
  lmp:
    type: string
    default: lmp
    description: LAMMPS binary
  mpirun:
    type: string
    default: "mpirun --allow-run-as-root --oversubscribe"
    description: MPI launcher prefix used when a DEM run has more than one rank
  overlay_figures:
    type: array
    items: {type: string}
    default: [binary-r2, lift, pair-choice, reduced-quat]
    description: >
      model-only paper figures that overlay two cases (case names differing in their last
      '-' token, e.g. ...-solveL and ...-solveS): lines for the first, symbols for the second
required: [scenes_dir, variant]
