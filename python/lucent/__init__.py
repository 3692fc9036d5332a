"""Lucent: transparent, depth-correct rendering of scanned point clouds (SPBR).

    import lucent
    cloud = lucent.read("scan.las")            # any format Lucent reads
    image = lucent.render(cloud, light="walls", width=800, height=600)
    lucent.save_png("scan.png", image)         # (H, W, 3) float32, linear

Render options are the `lucent render` flags with underscores for hyphens
(look_at for --look-at). Long jobs release the GIL; Ctrl+C cancels them and raises
KeyboardInterrupt. Library errors are ValueError naming the keyword ("opacity: must lie
in (0, 1), got 2"); notes on the data are LucentWarning.

Stable API: the names in __all__.
"""
from ._lucent import (  # noqa: F401
    LucentWarning,
    PointCloud,
    Prepared,
    __version__,
    normals,
    planes,
    prepare,
    read,
    render,
    save_png,
    write,
)

__all__ = [
    "LucentWarning",
    "PointCloud",
    "Prepared",
    "__version__",
    "normals",
    "planes",
    "prepare",
    "read",
    "render",
    "save_png",
    "write",
]
