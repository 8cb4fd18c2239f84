"""Map of the medium species' net upward force alpha_M(f_L, f_S) with its zero contour (paper fig. 7)."""

import sys

from analysis import figures as fg
from scene import load_scene

sys.stderr = open(snakemake.log[0], "w")

sc = load_scene(snakemake.input[0])
d = sc.diameters
medium = sorted(range(len(d)), key=lambda i: d[i])[1]
fig = fg.alpha_map_figure(d, sc.params["phi_max"], sc.params, medium, name=sc.species_names[medium])
fg.save(fig, snakemake.output[0][:-4], snakemake.config["figure_formats"])
