"""Particle frames as VTU (through meshio) and the ParaView ``.pvd`` collection.

Each frame ``particles_NNNNNN.vtu`` holds one vertex cell per particle and the
point data ``velocity`` (3 components, so ParaView treats it as a vector),
``pressure`` [Pa], ``density`` [kg/m^3], ``mass`` [kg per m of span: volume
m / rho], ``kind`` (0 fluid, 1 wall, 2 paddle) and ``id``, in id order.  ``particles.pvd`` lists every frame with its
physical time and is rewritten atomically after each frame, so it is valid
XML at any moment.
"""

from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from wcsph.io.atomic import replace_atomic, write_text


def frame_name(index):
    return f"particles_{index:06d}.vtu"


def write_frame(path, fields, pressure):
    """One VTU file from id-ordered fields (see ``State.by_id``) and their pressure."""
    n = fields["x"].shape[0]
    points = np.zeros((n, 3))
    points[:, 0] = fields["x"]
    points[:, 1] = fields["y"]
    vel = np.zeros((n, 3))
    vel[:, 0] = fields["u"]
    vel[:, 1] = fields["v"]
    mesh = meshio.Mesh(
        points,
        [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
        point_data={
            "velocity": vel,
            "pressure": np.asarray(pressure, np.float64),
            "density": fields["rho"].astype(np.float64),
            "mass": fields["m"].astype(np.float64),
            "kind": fields["kind"].astype(np.int32),
            "id": fields["id"].astype(np.int64),
        },
    )
    replace_atomic(path, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


class PVDWriter:
    """The collection file; ``add`` appends a dataset and rewrites the file atomically."""

    def __init__(self, path, entries=()):
        self.path = Path(path)
        self.entries = list(entries)  # (time, file name)

    def add(self, time, filename):
        self.entries.append((float(time), str(filename)))
        self.write()

    def write(self):
        rows = "\n".join(
            f'    <DataSet timestep="{t!r}" group="" part="0" file={quoteattr(f)}/>' for t, f in self.entries
        )
        text = (
            '<?xml version="1.0"?>\n'
            '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
            "  <Collection>\n"
            f"{rows}\n"
            "  </Collection>\n"
            "</VTKFile>\n"
        )
        write_text(self.path, text)
