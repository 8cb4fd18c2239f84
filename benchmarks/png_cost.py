"""CPU and size of a figure's PNG: matplotlib's own encoding (Pillow, zlib level 1) against analysis.png.

Renders the three model figures of a scene file once (its cases solved on a coarse grid: the
encoding depends on the pixels' count and look, not on the model's accuracy), then encodes each
rendered image with both, alternating, ``--repeats`` times, and prints the median CPU time per
encoder, the files' sizes, and whether the two files decode to the same pixels.

    python3 benchmarks/png_cost.py [config/scenes/reduced-quat.yaml] [--repeats 5] [--dpi 200]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import matplotlib.image as mimage  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

from analysis import figures as fg  # noqa: E402
from analysis.png import write_png  # noqa: E402
from figure_cost import panels_of  # noqa: E402


def rendered(kind: str, cases, dpi: int) -> np.ndarray:
    """The figure's pixels as fg.save renders them (uncropped, as the model figures are saved)."""
    fig = fg.cases_figure(kind, cases)
    image = np.array(fg.rendered_rgba(fig, dpi))
    fg.plt.close(fig)
    return image


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", type=Path, nargs="?", default=ROOT / "config" / "scenes" / "reduced-quat.yaml")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--dpi", type=int, default=200)
    args = p.parse_args(argv)
    if not args.scene.is_file():
        print(f"png_cost: {args.scene}: no such scene file", file=sys.stderr)
        return 2
    cases = panels_of(args.scene, cells=32)
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ("ycom", "profiles", "vavg"):
            image = rendered(kind, cases, args.dpi)
            pillow, ours = Path(tmp) / "pillow.png", Path(tmp) / "ours.png"
            cpu = {"pillow": [], "ours": []}
            for _ in range(max(1, args.repeats)):
                start = time.process_time()
                mimage.imsave(pillow, image, format="png", dpi=args.dpi, pil_kwargs={"compress_level": 1})
                cpu["pillow"].append(time.process_time() - start)
                start = time.process_time()
                write_png(ours, image, args.dpi, {"Software": fg.PNG_SOFTWARE})
                cpu["ours"].append(time.process_time() - start)
            with Image.open(pillow) as a, Image.open(ours) as b:
                same = np.array_equal(np.asarray(a.convert("RGBA")), np.asarray(b.convert("RGBA")))
            print(f"{kind:>8} ({image.shape[1]} x {image.shape[0]} px): Pillow {statistics.median(cpu['pillow']):.3f} s, "
                  f"{pillow.stat().st_size / 1e3:.0f} kB; analysis.png {statistics.median(cpu['ours']):.3f} s, "
                  f"{ours.stat().st_size / 1e3:.0f} kB (median CPU of {len(cpu['ours'])}); "
                  f"same pixels: {'yes' if same else 'NO'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
